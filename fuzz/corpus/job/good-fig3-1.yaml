# Seed Fig. 3.1: single concentrated force (La = Lp = 0) over 1, 3 and 5 spans, k modes.
guideway: 1
name: fig3-1
description: Y_m and M_tm of a single moving force versus Vc (seed Fig. 3.1)
study: response
solver: partial
fixed:
  La: 0
  Lp: 0
  xi_m: 0
sweep:
  - grid:
      k: [1, 3, 5]
      Vc: {from: 0.05, to: 2.5, step: 0.05}
outputs: [Ym, Mtm, Ym_span]
