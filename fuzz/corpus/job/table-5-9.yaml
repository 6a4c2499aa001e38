description: Seed Table 5.9 - vehicle pitch inertia Iv 1 (uniform body) to 3 (mass at the attachments), 80,000 lb 1 Hz vehicle, 100 ft, 1 and 3 spans, 150 and 300 mph
guideway: 1
name: table-5-9
study: design
fixed:
  weight: 80000 lb
  pad_length: 30 ft
  attachment_length: 50 ft
  fv: 1 Hz
  xi_v: 0.25
  K: 10
  Mu: 0
  span_length: 100 ft
  E: 5e6 psi
  density: 150 lb/ft^3
  xi_m: 0
  section: twin_i_beam
  comfort: dot-tlv-1975
sweep:
  - grid:
      speed: [150 mph, 300 mph]
      k: [1, 3]
      Iv: [1.0, 1.5, 2.0, 2.5, 3.0]
