# Seed Table 3.1, vehicle-guideway systems A and B (section 3.5, Figs. 3.16-3.19): 75,000 lb
# vehicles with 1.0 Hz suspensions crossing single 100 ft spans at 300 mph, unsprung to sprung
# mass ratio 0.25. A: 8.34 ft span (about 0.05 g); B: 6.43 ft span (about 0.1 g).
# Fully coupled here; table-3-1-partial.yaml runs the same systems with the constant force model.
description: Seed Table 3.1 and Figs. 3.16-3.19 - vehicles A (0.05 g) and B (0.1 g), 300 mph, single 100 ft span, fully coupled
guideway: 1
name: table-3-1
study: response
solver: coupled
fixed:
  k: 1
  La: 0.5
  Lp: 0.3
  K: 10
  Mu: 0.25
  Iv: 1.0
  xi_v: 0.25
  xi_m: 0.0
sweep:
  - zip:                 # system A, system B
      Vc: [0.75, 0.95]
      Omega: [5.89, 4.65]
      M: [0.24, 0.28]
outputs: [Ym, Mtm, Yof_max, Yor_max, peak_accel_front_g, peak_accel_rear_g, rms_front, rms_rear, force_variation, histories]
