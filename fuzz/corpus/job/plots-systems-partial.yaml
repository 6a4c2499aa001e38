# Plot scripts (issue 7): coupled against partially coupled histories like the report's
# Figs. 3.16-3.19 - the vehicle-guideway systems A and B of seed Table 3.1 (75,000 lb, 1 Hz
# suspensions, 100 ft single spans, 300 mph), constant force model. plots-systems-coupled.yaml
# is the same job with the fully coupled solver.
guideway: 1
name: plots-systems-partial
study: response
solver: partial
fixed:
  k: 1
  La: 0.5
  Lp: 0.3
  K: 10
  Mu: 0.25
  Iv: 1.0
  xi_v: 0.25
  xi_m: 0.0
sweep:
  - zip:
      Vc: [0.75, 0.95]
      Omega: [5.89, 4.65]
      M: [0.24, 0.28]
outputs: [histories, peak_accel_front_g, peak_accel_rear_g, force_variation]
