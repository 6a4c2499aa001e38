# Seed Table 2.2: accuracy of m = k modes against m = 2k and 3k in the fully coupled simulation
# (80,000 lb air cushion vehicle, 100 ft single and three-span guideways; report section 2.5).
# The report's values are withheld from our copy; docs/coupled.md lists what this engine gives.
description: Seed Table 2.2 - mode-count study, fully coupled, m = k, 2k, 3k modes on 1- and 3-span 100 ft guideways at Vc 1 and 2
guideway: 1
name: table-2-2
study: response
solver: coupled
fixed:
  M: 0.15
  Omega: 2.2
  La: 0.5
  Lp: 0.3
  K: 10
  Mu: 0.0
  Iv: 1.0
  xi_v: 0.25
  xi_m: 0.0
sweep:
  - zip:                 # modes are multiples of k: m = k, 2k, 3k
      k: [1, 1, 1, 3, 3, 3]
      modes: [1, 2, 3, 3, 6, 9]
  - grid:
      Vc: [1.0, 2.0]
outputs: [Ym, Mtm, Ym_span, Yof_max, Yor_max, peak_accel_front_g, peak_accel_rear_g, force_variation]
