# expect: 7:3: fixed.speed: give Vc or speed, not both (the crossing frequency ratio follows from speed)
# schema: accept
guideway: 1
name: bad-conflict
fixed:
  Vc: 1.0
  speed: 150 mph
  span_length: 100 ft
  height: 6 ft
