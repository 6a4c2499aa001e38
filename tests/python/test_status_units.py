"""`guideway status --units us|si` (issue 11 item 7): failed cases are listed with their swept
parameters as written, in the units asked for (default: the job's `units:`), from the journal
and from a cube alone."""
import subprocess

from engine_binary import guideway_binary

# vc_max 0.06 leaves no fixed point of the design iteration: every case fails, with a message.
JOB = """guideway: 1
name: status-units
study: design
units: us
fixed: {weight: 80000 lb, k: 3, fv: 2 Hz, pad_length: 30 ft, attachment_length: 50 ft, vc_max: 0.06}
sweep:
  - grid:
      speed: [150 mph, 200 mph]
      span_length: [100 ft]
"""


def gw(*args, cwd):
    return subprocess.run([guideway_binary(), *args], cwd=cwd, capture_output=True, text=True, timeout=60)


def test_status_lists_failed_cases_with_parameters_in_the_users_units(tmp_path):
    (tmp_path / "j.yaml").write_text(JOB)
    run = gw("run", "j.yaml", "-o", "c.h5", "--quiet", cwd=tmp_path)
    assert run.returncode == 1, run.stderr  # finished, every case failed (contract exit 1)
    us = gw("status", "c.h5", cwd=tmp_path)
    assert us.returncode == 0, us.stderr
    assert "(speed=150 mph, span_length=100 ft)" in us.stdout
    assert "(speed=200 mph, span_length=100 ft)" in us.stdout
    si = gw("status", "c.h5", "--units", "si", cwd=tmp_path)
    # 150 mph = 67.056 m/s exactly; 100 ft = 30.48 m exactly.
    assert "(speed=67.056 m/s, span_length=30.48 m)" in si.stdout
    (tmp_path / "c.h5.journal").unlink()  # the cube alone gives the same lines
    alone = gw("status", "c.h5", "--units", "us", cwd=tmp_path)
    assert "(cube)" in alone.stdout and "(speed=150 mph, span_length=100 ft)" in alone.stdout
    bad = gw("status", "c.h5", "--units", "furlongs", cwd=tmp_path)
    assert bad.returncode == 2 and "--units" in bad.stderr
