# expect: 9:7: sweep[0].zip.pad_length: zip lists must have equal lengths: span_length has 3 values, pad_length has 2
# schema: accept
guideway: 1
name: bad-zip-unequal
fixed: {Vc: 1.0}
sweep:
  - zip:
      span_length: [50 ft, 100 ft, 150 ft]
      pad_length: [15 ft, 30 ft]
