# expect: 8:3: fixed.Vc: duplicate key (first given at line 6); each key may appear once
# schema: accept
guideway: 1
name: bad-duplicate-key
fixed:
  Vc: 1.0
  La: 0.5
  Vc: 2.0
