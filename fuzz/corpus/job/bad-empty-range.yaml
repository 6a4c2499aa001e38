# expect: 7:11: sweep[0].grid.Vc: empty range: from 2.5 to 0.05 in steps of 0.05 gives no value
# schema: accept
guideway: 1
name: bad-empty-range
sweep:
  - grid:
      Vc: {from: 2.5, to: 0.05, step: 0.05}
