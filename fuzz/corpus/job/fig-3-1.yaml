description: Seed Fig. 3.1 - maximum mid-span deflection under a single traveling force, 1 and 3 spans (k modes), span damping 0 and 0.02, Vc 0.05-3
guideway: 1
name: fig-3-1
study: response
solver: partial
fixed:
  La: 0
  Lp: 0
sweep:
  - grid:
      k: [1, 3]
      xi_m: [0, 0.02]
      Vc: {from: 0.05, to: 3.0, step: 0.025}
outputs: [Ym, Mtm, Ym_span]
