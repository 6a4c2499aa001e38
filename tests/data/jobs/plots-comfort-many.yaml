# Plot scripts (issue 11.8): the plots-comfort guideway at 26 speeds, too many for one legend entry
# each. The guideway (as plots-comfort.yaml) is that of the report's design example (Tables 4.3 and 4.4: k = 3, 100 ft spans, I = 1.9e6 in^4 of
# concrete with E = 5e6 psi, a = 2490 in^2 at 150 lb/ft^3; 80,000 lb vehicle, f_v = 2 Hz,
# l_a = 50 ft, l_p = 30 ft).
# EI = 5e6 psi * 1.9e6 in^4; mass per length = 150 lb/ft^3 * 2490 in^2 / 144 = 2594 lb/ft.
guideway: 1
name: plots-comfort-many
study: response
solver: partial
fixed:
  k: 3
  span_length: 100 ft
  EI: 9.5e12 lb*in^2
  mass_per_length: 2594 lb/ft
  weight: 80000 lb
  fv: 2 Hz
  xi_v: 0.25
  K: 10
  Mu: 0.0
  Iv: 1.0
  attachment_length: 50 ft
  pad_length: 30 ft
  xi_m: 0.0
sweep:
  - grid:
      speed: {from: 50 mph, to: 300 mph, step: 10 mph}   # 26 cases (issue 11.8: 26 legend entries)
outputs: [rms_front, rms_rear, freq_ratio, peak_accel_front_g, peak_accel_rear_g]
