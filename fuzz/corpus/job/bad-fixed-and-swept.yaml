# expect: 9:7: sweep[0].grid.Vc: "Vc" is both fixed (fixed.Vc at line 6); give each parameter once
# schema: accept
guideway: 1
name: bad-fixed-and-swept
fixed:
  Vc: 1.0
sweep:
  - grid:
      Vc: [0.5, 1.0]
