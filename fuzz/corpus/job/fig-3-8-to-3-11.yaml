description: Seed Figs. 3.8-3.11 - influence of vehicle length (La 0.8, 1.6) and pad length (Lp 0, 0.5) on Ym and Mtm, 1 and 3 spans
guideway: 1
name: fig-3-8-to-3-11
study: response
solver: partial
sweep:
  - grid:
      k: [1, 3]
      La: [0.8, 1.6]
      Lp: [0, 0.5]
      Vc: {from: 0.05, to: 3.0, step: 0.025}
outputs: [Ym, Mtm]
