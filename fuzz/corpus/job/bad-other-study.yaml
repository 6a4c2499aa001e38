# expect: 11:3: fixed.Vc: "Vc" is a response-study parameter; this is a design study
# schema: reject
guideway: 1
name: bad-other-study
study: design
fixed:
  weight: 80000 lb
  speed: 150 mph
  span_length: 100 ft
  fv: 2 Hz
  Vc: 0.66
