# Plot scripts (issue 7): a cube with a failed case. System A of seed Table 3.1, fully coupled;
# the second case is allowed only 2 span crossings to reach the steady state, so it fails with the
# solver's message (exit code 1, cube written). The scripts must draw it as a gap and the report
# must list it with its message.
guideway: 1
name: plots-failures
study: response
solver: coupled
fixed:
  k: 1
  La: 0.5
  Lp: 0.3
  K: 10
  Mu: 0.25
  Iv: 1.0
  xi_v: 0.25
  M: 0.24
  Omega: 5.89
sweep:
  - zip:
      Vc: [0.75, 0.95]
      max_crossings: [60, 2]
outputs: [Ym, Mtm, peak_accel_front_g]
