guideway: 1
name: comfort-check
description: comfort check of an existing 3 x 100 ft twin I-beam guideway, 50 to 300 mph
study: response
fixed:
  k: 3
  span_length: 100 ft
  height: 4 ft                 # twin_i_beam section (default), 5e6 psi, 150 lb/ft^3 concrete
  weight: 60000 lb
  fv: 1 Hz
  comfort: dot-tlv-1975
sweep:
  - grid:
      speed: {from: 50 mph, to: 300 mph, step: 25 mph}
