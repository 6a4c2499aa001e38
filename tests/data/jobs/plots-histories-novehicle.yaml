# Plot scripts (issue 11.8): plots-histories.yaml without the vehicle frequency scale: deflection
# histories but no acceleration histories, so an acceleration panel has nothing to draw.
# (La = 0.8, Lp = 0, xi_m = 0, single and three-span guideways, Vc = 1 and 2.)
guideway: 1
name: plots-histories-novehicle
study: response
solver: partial
fixed:
  La: 0.8
  Lp: 0.0
  xi_m: 0.0
  # no Omega: the partially coupled solver has no vehicle scale, so no acceleration histories
  K: 10
  Mu: 0.0
  Iv: 1.0
  xi_v: 0.25
sweep:
  - grid:
      k: [1, 3]
      Vc: [1.0, 2.0]
outputs: [histories, Ym]
