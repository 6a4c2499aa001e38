# expect: 7:16: fixed.span_length: expected a length such as "100 ft" or "30 m", got "3 Hz" ("Hz" measures a frequency)
# schema: reject
guideway: 1
name: bad-unit-mismatch
fixed:
  Vc: 1.0
  span_length: 3 Hz
