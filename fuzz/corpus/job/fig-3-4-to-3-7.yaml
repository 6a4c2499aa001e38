description: Seed Figs. 3.4-3.7 - influence of pad length (Lp 0, 0.5, 1) on Ym and Mtm, 1 and 3 spans, span damping 0 and 0.1
guideway: 1
name: fig-3-4-to-3-7
study: response
solver: partial
fixed:
  La: 0
sweep:
  - grid:
      k: [1, 3]
      xi_m: [0, 0.1]
      Lp: [0, 0.5, 1.0]
      Vc: {from: 0.05, to: 3.0, step: 0.025}
outputs: [Ym, Mtm]
