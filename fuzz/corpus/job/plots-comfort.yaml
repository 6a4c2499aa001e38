# Plot scripts (issue 7): rms body acceleration per harmonic at several speeds over the guideway
# of the report's design example (Tables 4.3 and 4.4: k = 3, 100 ft spans, I = 1.9e6 in^4 of
# concrete with E = 5e6 psi, a = 2490 in^2 at 150 lb/ft^3; 80,000 lb vehicle, f_v = 2 Hz,
# l_a = 50 ft, l_p = 30 ft), like the report's Fig. 4.4 (150, 135, 120, 105 and 90 mph).
# EI = 5e6 psi * 1.9e6 in^4; mass per length = 150 lb/ft^3 * 2490 in^2 / 144 = 2594 lb/ft.
guideway: 1
name: plots-comfort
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
      speed: [90 mph, 105 mph, 120 mph, 135 mph, 150 mph]
outputs: [rms_front, rms_rear, freq_ratio, peak_accel_front_g, peak_accel_rear_g]
