# Plot scripts (issue 7): span material like the report's Figs. 5.1 (150 mph): designs for two
# vehicle weights, two suspension frequencies, single and three-span guideways, 50 and 100 ft
# spans (the vehicle of Table 4.3: l_a = 50 ft, l_p = 30 ft, K = 10, xi_v = 0.25, Iv = 1).
guideway: 1
name: plots-design
study: design
fixed:
  speed: 150 mph
  attachment_length: 50 ft
  pad_length: 30 ft
  xi_v: 0.25
  K: 10
  Mu: 0.0
  Iv: 1.0
  xi_m: 0.0
sweep:
  - grid:
      weight: [40000 lb, 80000 lb]
      fv: [1 Hz, 2 Hz]
      k: [1, 3]
      span_length: [50 ft, 100 ft]
