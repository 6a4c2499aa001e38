# expect: 8:11: sweep[0].grid.Vc: empty list: a swept key needs at least one value
# schema: reject
guideway: 1
name: bad-empty-list
fixed: {k: 1}
sweep:
  - grid:
      Vc: []
