# expect: 7:3: fixed.spn_length: unknown parameter "spn_length"; did you mean "span_length"?
# schema: reject
guideway: 1
name: bad-unknown-key
fixed:
  Vc: 1.0
  spn_length: 100 ft
