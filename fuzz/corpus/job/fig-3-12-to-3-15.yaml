description: Seed Figs. 3.12-3.15 - front and rear suspension deflections against time, La 0.8, Lp 0 and 0.5, 1 and 3 spans, Vc 1 and 2 (histories)
guideway: 1
name: fig-3-12-to-3-15
study: response
solver: partial
fixed:
  La: 0.8
  xi_m: 0
sweep:
  - grid:
      k: [1, 3]
      Lp: [0, 0.5]
      Vc: [1.0, 2.0]
outputs: [Yof_max, Yor_max, Ym, histories]
