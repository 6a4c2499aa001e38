# expect: 6:6: fixed.k: k must be in [1, 20], got 0
# schema: reject
guideway: 1
name: bad-range-value
fixed:
  k: 0
  Vc: 1
