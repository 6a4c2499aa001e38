# expect: 9:26: sweep[0].grid.pad_length: pad_length must be >= 0 m, got -0.6096 m
# schema: reject
guideway: 1
name: bad-negative-length
fixed: {Vc: 1.0, span_length: 100 ft}
sweep:
  - grid:
      # a typo: minus two feet
      pad_length: [1 ft, -2 ft]
