# Plot scripts (issue 7): suspension deflection histories like the report's Figs. 3.12 and 3.14
# (La = 0.8, Lp = 0, xi_m = 0, single and three-span guideways, Vc = 1 and 2), with a vehicle
# (Omega, M and the Table 4.3 suspension) so the body acceleration histories exist too.
guideway: 1
name: plots-histories
study: response
solver: partial
fixed:
  La: 0.8
  Lp: 0.0
  xi_m: 0.0
  Omega: 0.5
  M: 0.2
  K: 10
  Mu: 0.0
  Iv: 1.0
  xi_v: 0.25
sweep:
  - grid:
      k: [1, 3]
      Vc: [1.0, 2.0]
outputs: [histories, Ym, Yof_max, Yor_max, peak_accel_front]
