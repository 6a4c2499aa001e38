description: Seed Table 5.8 - camber - 80,000 lb 1 Hz vehicle on 100 ft spans, uncambered vs cosine precamber with a tolerance band, 150 and 300 mph
guideway: 1
name: table-5-8
study: design
fixed:
  weight: 80000 lb
  pad_length: 30 ft
  attachment_length: 50 ft
  fv: 1 Hz
  xi_v: 0.25
  K: 10
  Mu: 0
  Iv: 1
  span_length: 100 ft
  E: 5e6 psi
  density: 150 lb/ft^3
  xi_m: 0
  section: twin_i_beam
  comfort: dot-tlv-1975
sweep:
  - grid:
      speed: [150 mph, 300 mph]
  - zip:            # camber in y*; bands from the text: 0.6 +-33 % (1 span), 0.4 +-20 % (3 spans)
      k: [1, 1, 3, 3]
      camber: [0, 0.6, 0, 0.4]
      camber_min: [0, 0.4, 0, 0.32]
      camber_max: [0, 0.8, 0, 0.48]
