# A span given by EI and mass per length (SI); a list block of explicit cases.
guideway: 1
name: given-beam
fixed:
  span_length: 30.48 m
  EI: 2.8e10 N*m^2
  mass_per_length: 4800 kg/m
  weight: 356 kN
  Omega: 1.2
sweep:
  - list:
      - {speed: 150 mph, xi_m: 0.02}
      - {speed: 67 m/s, xi_m: 0.05}
      - {speed: 300 km/h, xi_m: 0}
  - grid:
      Lp: {linspace: [0, 0.5, 3]}
