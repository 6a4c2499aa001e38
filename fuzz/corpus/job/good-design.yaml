# Seed Chapter 4 design example (Table 4.4): 80,000 lb, 150 mph, 100 ft spans, fv = 2 Hz.
guideway: 1
name: design-table-4-4
study: design
fixed:
  weight: 80000 lb
  speed: 150 mph
  fv: 2 Hz
  pad_length: 30 ft
  attachment_length: 50 ft
  E: 5e6 psi
  density: 150 lb/ft^3
  section: twin_i_beam
  comfort: dot-tlv-1975
  check_speeds: {from: 90 mph, to: 150 mph, step: 30 mph}
  peak_limit: 0.07 g
sweep:
  - grid:
      k: [1, 3]
      span_length: [50 ft, 100 ft, 150 ft]
