# expect: 7:3: fv: missing: a design study needs fv (required: weight, speed, span_length, fv); add it under fixed: or sweep:
# schema: accept
guideway: 1
name: bad-missing-required
study: design
fixed:
  weight: 80000 lb
  speed: 150 mph
  span_length: 100 ft
