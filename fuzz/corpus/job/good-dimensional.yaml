# A response study on a given guideway, in US units: Vc, Omega, M, La and Lp follow from these.
guideway: 1
name: dimensional-response
study: response
solver: auto
fixed:
  speed: 150 mph
  weight: 80000 lb
  fv: 2 Hz
  height: 6.5 ft
  section: twin_i_beam
  E: 5e6 psi
  density: 150 lb/ft^3
  k: 3
sweep:
  - zip:
      span_length: [50 ft, 100 ft, 150 ft]
      pad_length: [15 ft, 30 ft, 45 ft]
      attachment_length: [25 ft, 50 ft, 75 ft]
  - grid:
      xi_v: [0.1, 0.25, 0.5]
outputs: [Ym, Mtm, rms_front, rms_rear, histories]
