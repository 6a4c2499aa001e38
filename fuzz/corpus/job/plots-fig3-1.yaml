# Plot scripts (issue 7): response curves like the report's Fig. 3.1 - the maximum mid-span
# deflection Ym of single and three-span guideways under one concentrated force (La = Lp = 0),
# against the crossing frequency ratio Vc. Used by tests/python/test_plots.py and by the README
# figure docs/img/fig3-1-response.png (docs/plots.md lists the commands).
guideway: 1
name: plots-fig3-1
study: response
solver: partial
fixed:
  La: 0.0
  Lp: 0.0
  xi_m: 0.0
sweep:
  - grid:
      k: [1, 3]
      Vc: {from: 0.05, to: 3.0, step: 0.05}
outputs: [Ym, Mtm, Ym_span]
