description: Seed Tables 5.2-5.4 by the report's own procedure (design_vc appendix-f, stress_from deflection) - 150 mph, three vehicles of Table 5.1 x 1-3 spans x f_v 1/2 Hz x 50/100/150 ft (54 designs)
guideway: 1
name: report-tables-5-2-to-5-4-appendix-f
study: design
fixed:
  speed: 150 mph
  xi_v: 0.25
  K: 10
  Mu: 0
  Iv: 1
  E: 5e6 psi
  density: 150 lb/ft^3
  xi_m: 0
  section: twin_i_beam
  comfort: dot-tlv-1975
  design_vc: appendix-f    # the report's Chapter 4 hand procedure on the Vc of its Appendix F (docs/design.md)
  stress_from: deflection  # the report's sigma = pi^2 E c y_m / l_s^2
sweep:
  - zip:            # the vehicles of Table 5.1: cushions along 75 % of the length
      weight: [40000 lb, 80000 lb, 120000 lb]
      pad_length: [15 ft, 30 ft, 45 ft]
      attachment_length: [25 ft, 50 ft, 75 ft]
  - grid:
      k: [1, 2, 3]
      fv: [1 Hz, 2 Hz]
      span_length: [50 ft, 100 ft, 150 ft]
