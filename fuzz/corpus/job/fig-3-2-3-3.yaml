description: Seed Figs. 3.2-3.3 - influence of span damping (0, 0.05, 0.1) on Ym and Mtm for a single force crossing 1, 3 and 5 spans
guideway: 1
name: fig-3-2-3-3
study: response
solver: partial
fixed:
  La: 0
  Lp: 0
sweep:
  - grid:
      k: [1, 3, 5]
      xi_m: [0, 0.05, 0.1]
      Vc: {from: 0.05, to: 3.0, step: 0.025}
outputs: [Ym, Mtm]
