# Design with a user comfort table, a user section table and a camber tolerance band.
guideway: 1
name: design-tables
study: design
fixed:
  weight: 356 kN
  speed: 67 m/s
  span_length: 30 m
  fv: 1.5 Hz
  comfort:
    table:
      - [1 Hz, 0.069 g]
      - [3 Hz, 0.04 g]
      - [12 Hz, 0.04 g]
      - [25 Hz, 0.083 g]
  comfort_scale: 1.5
  section:
    table:
      - [1.0 m, 0.10 m^4, 1.2 m^2]
      - [2.0 m, 0.55 m^4, 1.6 m^2]
      - [3.0 m, 1.50 m^4, 2.0 m^2]
  camber: 0.5
  camber_min: 0.33
  camber_max: 0.67
  vc_min: 0.1
  vc_max: 3
outputs: [EI, height, area, Vc, comfort_ratio, converged]
