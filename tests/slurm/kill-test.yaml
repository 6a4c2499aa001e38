# A job slow enough to kill a shard while it computes (tests/slurm/run_slurm_test.sh and
# tests/python/test_scale_out.py): sweeps/slurm-smoke.yaml's physics on a finer Vc grid with
# 4096 time steps per span crossing, 3 x 400 x 2 = 2400 cases, about 2 s per shard of 4 on one
# core of the development machine (a few ms per case).
guideway: 1
name: kill-test
study: response
solver: partial
fixed:
  La: 0.5
  Lp: 0.1
  Omega: 0.5
  M: 0.5
  xi_m: 0.02
  steps_per_span: 4096
sweep:
  - grid:
      k: [1, 3, 5]
      Vc: {linspace: [0.05, 2.5, 400]}
      xi_v: [0.1, 0.25]
