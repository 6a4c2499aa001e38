# expect: 6:6: fixed.k: k must be >= 1, got 0
# schema: reject
guideway: 1
name: bad-range-value
fixed:
  k: 0
  Vc: 1
