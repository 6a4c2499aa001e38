description: Seed Fig. 4.4 - rms accelerations of the six harmonics on the Table 4.4 guideway (designed at 150 mph) at 150, 135, 120, 105 and 90 mph
guideway: 1
name: fig-4-4
study: design
fixed:              # the Table 4.3 design example
  speed: 150 mph
  weight: 80000 lb
  pad_length: 30 ft
  attachment_length: 50 ft
  fv: 2 Hz
  xi_v: 0.25
  K: 10
  Mu: 0
  Iv: 1
  span_length: 100 ft
  k: 3
  E: 5e6 psi
  density: 150 lb/ft^3
  xi_m: 0
  section: twin_i_beam
  comfort: dot-tlv-1975
sweep:
  - grid:           # one check speed per case: plot check_accel_rms_front/rear over
                    # (check_speeds, harmonic); the design itself is the same in every case
      check_speeds: [150 mph, 135 mph, 120 mph, 105 mph, 90 mph]
