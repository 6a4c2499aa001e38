# expect: 6:7: fixed.Vc: expected a bare number such as 0.5, got "fast" (no number at the start)
# schema: reject
guideway: 1
name: bad-wrong-type
fixed:
  Vc: fast
