# A small partially coupled response sweep for the scale-out tests (tests/slurm/run_slurm_test.sh,
# tests/python/test_shards.py): 2 x 24 x 2 = 96 cases of a two-pad vehicle on single and
# three-span continuous guideways, seconds on one core. Small enough to run three ways (one machine,
# shards, Slurm array) in a CI job; big enough that every shard of --tasks 3..8 has work.
guideway: 1
name: slurm-smoke
study: response
solver: partial
fixed:
  La: 0.5
  Lp: 0.1
  Omega: 0.5
  M: 0.5
  xi_m: 0.02
sweep:
  - grid:
      k: [1, 3]
      Vc: {from: 0.1, to: 2.4, step: 0.1}
      xi_v: [0.1, 0.25]
outputs: [Ym, Mtm, Ym_span, af, ar, rms_front, rms_rear]
