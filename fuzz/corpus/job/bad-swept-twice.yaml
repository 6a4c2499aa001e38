# expect: 10:7: sweep[1].zip.Vc: "Vc" is swept twice (also sweep[0].grid.Vc at line 7); give each parameter once
# schema: accept
guideway: 1
name: bad-swept-twice
sweep:
  - grid:
      Vc: [0.5, 1.0]
  - zip:
      k: [1, 3]
      Vc: [2, 3]
