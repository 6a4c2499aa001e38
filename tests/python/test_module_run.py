"""`guideway.run` against `guideway run` (issue 14, "Must show"): the same cube bit for bit (every
dataset's type, shape and bytes; every attribute but `created` and `history`, which hold the
time the cube was written), the same journal, so that each resumes the other after a SIGKILL
(as tests/python/test_resume_kill.py does for the CLI alone); Ctrl-C (KeyboardInterrupt) leaves a
resumable journal; `guideway.open` gives an xarray.Dataset with units and long names."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from engine_binary import guideway_binary
from guideway_module import load, python_env

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_resume_kill import JOB as KILL_JOB, read_journal  # noqa: E402  (journal format and job, once)

# Attributes that record when and by which build the cube was written (cube.cpp), not what it
# holds: compared apart (git_commit: each cube names the build of the engine that wrote it).
TIME_ATTRS = {"created", "history", "git_commit"}

SMALL_JOB = """guideway: 1
name: pysmall
study: response
solver: partial
fixed:
  span_length: 100 ft
  EI: 9.5e12 lb*in^2
  mass_per_length: 2.6 slug/ft
  weight: 80000 lb
  La: 0.5
  Lp: 0.3
sweep:
  - grid:
      k: [1, 3]
      speed: [90 mph, 120 mph, 150 mph, 200 mph]
  - zip:
      xi_m: [0.0, 0.02]
      Mu: [0.0, 0.25]
"""

# 2 x 5000 x 2 = 20,000 cheap cases: long enough to be killed midway (test_resume_kill's job,
# five times as many speeds).
BIG_JOB = KILL_JOB.replace("name: killme", "name: pybig").replace("{linspace: [0.05, 2.5, 1000]}",
                                                                  "{linspace: [0.05, 2.5, 5000]}")
BIG_CASES = 20000


@pytest.fixture(scope="module")
def gw():
    return load()


def cli(*args, **kw):
    return subprocess.run([guideway_binary(), *args], capture_output=True, text=True, timeout=600, **kw)


def contents(path):
    """Every dataset (dtype, shape, bytes) and every attribute (root, groups, datasets)."""
    data, attrs = {}, {}
    with h5py.File(path, "r") as f:
        def attr_map(obj):
            return {k: np.asarray(v).tobytes() if not isinstance(v, (str, bytes)) else v
                    for k, v in obj.attrs.items() if k not in ("DIMENSION_LIST", "REFERENCE_LIST")}
        attrs["/"] = {k: v for k, v in attr_map(f).items() if k not in TIME_ATTRS}

        def visit(name, obj):
            attrs[name] = attr_map(obj)
            if isinstance(obj, h5py.Dataset):
                v = obj[()]
                data[name] = (str(obj.dtype), obj.shape,
                              v.tobytes() if isinstance(v, np.ndarray) and v.dtype.kind != "O" else repr(v))
        f.visititems(visit)
    return data, attrs


def commit_of(path):
    with h5py.File(path, "r") as f:
        v = f.attrs["git_commit"]
    return v.decode() if isinstance(v, bytes) else str(v)


def assert_same_cube(a, b):
    da, aa = contents(a)
    db, ab = contents(b)
    import guideway

    cli_version = subprocess.run([guideway_binary(), "--version"], capture_output=True, text=True).stdout
    for p in (a, b):  # the writer's own build: the CLI's (--version) or the module's
        assert f"(git {commit_of(p)})" in cli_version or commit_of(p) == guideway._core.git_commit, p
    assert sorted(da) == sorted(db)
    for name in da:
        assert da[name] == db[name], name  # dtype, shape and every byte
    assert aa == ab


@pytest.fixture(scope="module")
def small_job(tmp_path_factory):
    d = tmp_path_factory.mktemp("pyrun")
    job = d / "pysmall.yaml"
    job.write_text(SMALL_JOB)
    ref = d / "cli" / "pysmall.h5"
    r = cli("run", str(job), "-o", str(ref), "-j", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    return job, ref


def test_run_writes_the_cli_cube_bit_for_bit(gw, small_job, tmp_path):
    job, ref = small_job
    seen = []
    out = gw.run(job, output=tmp_path / "py" / "pysmall.h5", jobs=2,
                 progress=lambda f, x, p: seen.append((f, x, p)))
    assert out == str(tmp_path / "py" / "pysmall.h5")
    assert_same_cube(ref, out)
    # the journals hold the same records (the order of completion may differ with -j 2)
    hj, rj = read_journal(str(ref) + ".journal")
    hp, rp = read_journal(out + ".journal")
    assert hj == hp and sorted(rj) == sorted(rp)
    # progress: up to all 16 planned cases, never backwards
    assert seen[0][2] == 16 and seen[-1] == (16, 0, 16)
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:]))


def test_run_with_one_worker_is_the_same_cube(gw, small_job, tmp_path):
    job, ref = small_job
    assert_same_cube(ref, gw.run(str(job), output=str(tmp_path / "j1.h5"), jobs=1, progress=False))


def test_run_of_a_dict_job_computes_the_same_cases(gw, small_job, tmp_path):
    """A job given as a dict: its text (JSON, which YAML reads) is what the cube records and
    hashes, so job_yaml and job_sha256 differ; the cases (ids) and every output do not."""
    import yaml

    job, ref = small_job
    spec = yaml.safe_load(SMALL_JOB)
    out = gw.run(spec, output=tmp_path / "dict.h5", progress=False)
    da, _ = contents(ref)
    db, _ = contents(out)
    assert sorted(da) == sorted(db)
    for name in da:
        if not name.startswith("guideway/journal"):
            assert da[name] == db[name], name


def test_rerun_resumes_and_fresh_recomputes(gw, small_job, tmp_path):
    job, ref = small_job
    out = tmp_path / "again.h5"
    gw.run(job, output=out, progress=False)
    seen = []
    gw.run(job, output=out, progress=lambda f, x, p: seen.append(f))
    assert seen and min(seen) == 16  # everything finished already: nothing recomputed
    seen.clear()
    gw.run(job, output=out, resume=False, progress=lambda f, x, p: seen.append(f))
    assert min(seen) == 0 and max(seen) == 16  # --fresh
    assert_same_cube(ref, out)


def test_bad_job_raises_job_error_with_the_cli_message(gw, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SMALL_JOB.replace("span_length: 100 ft", "span_length: 100"))
    r = cli("run", str(bad), "-o", str(tmp_path / "bad.h5"))
    assert r.returncode == 2
    with pytest.raises(gw.JobError) as info:
        gw.run(bad, output=tmp_path / "bad.h5")
    assert str(info.value) == r.stderr.strip()  # the diagnostics lines, file:line:column: key: ...
    assert info.value.key == "fixed.span_length" or "span_length" in info.value.key
    assert not (tmp_path / "bad.h5").exists()


def test_io_error_is_storage_error_with_the_cli_message(gw, small_job, tmp_path):
    job, _ = small_job
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    r = cli("run", str(job), "-o", str(blocker / "x.h5"))
    assert r.returncode == 3
    with pytest.raises(gw.StorageError) as info:
        gw.run(job, output=blocker / "x.h5")
    assert isinstance(info.value, OSError)
    assert "error: " + str(info.value) == r.stderr.strip()


def test_open_gives_a_dataset_with_units_and_long_names(gw, small_job):
    _, ref = small_job
    ds = gw.open(ref)
    with h5py.File(ref, "r") as f:
        for o in gw.outputs("response"):
            if o["name"] not in f:
                continue
            assert ds[o["name"]].attrs["units"] == o["units"], o["name"]
            assert ds[o["name"]].attrs["long_name"] == o["long_name"], o["name"]
            stored = f[o["name"]][()].astype(float)
            if "_FillValue" in f[o["name"]].attrs:  # CF: xarray reads the fill value as NaN
                stored[stored == f[o["name"]].attrs["_FillValue"]] = np.nan
            np.testing.assert_array_equal(ds[o["name"]].values, stored)
    assert ds["speed"].attrs["units"] == "m/s"
    np.testing.assert_allclose(ds["speed"].values, [90 * 0.44704, 120 * 0.44704, 150 * 0.44704,
                                                    200 * 0.44704], rtol=1e-15)
    assert ds["Ym"].sel(k=3).dims[0] == "speed"
    ds.close()


# ----------------------------------------------------------------------------- killed runs


@pytest.fixture(scope="module")
def big_job(tmp_path_factory):
    d = tmp_path_factory.mktemp("pybig")
    job = d / "pybig.yaml"
    job.write_text(BIG_JOB)
    ref = d / "ref" / "pybig.h5"
    r = cli("run", str(job), "-o", str(ref), "-j", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    return job, ref


def kill_midway(cmd, journal, env=None, sig=signal.SIGKILL, at=2000):
    """Starts `cmd`, waits until its journal holds `at` records, sends `sig`; returns the records
    journaled before it died."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and len(read_journal(journal, tolerate_torn=True)[1]) >= at:
            break
        time.sleep(0.002)
    assert proc.poll() is None, "the run finished before it could be interrupted"
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    n = len(read_journal(journal, tolerate_torn=True)[1])
    assert at <= n < BIG_CASES, n
    return proc.returncode, err.decode(), n


def test_python_resumes_a_killed_cli_run(gw, big_job, tmp_path):
    job, ref = big_job
    out = tmp_path / "pybig.h5"
    journal = Path(str(out) + ".journal")
    code, _, before = kill_midway([guideway_binary(), "run", str(job), "-o", str(out), "-j", "2",
                                   "--quiet"], journal)
    assert code == -signal.SIGKILL
    seen = []
    gw.run(job, output=out, jobs=2, progress=lambda f, x, p: seen.append(f))
    assert seen[0] >= before - 1  # resumed: the journaled cases count as finished (a torn last
    assert seen[-1] == BIG_CASES  # record, if any, is recomputed)
    assert_same_cube(ref, out)
    _, records = read_journal(journal)
    assert len(records) == len({r[0] for r in records}) == BIG_CASES  # no case twice


PY_RUN = """
import sys, guideway
guideway.run(sys.argv[1], output=sys.argv[2], jobs=2, progress=False)
"""


def test_cli_resumes_a_killed_python_run(gw, big_job, tmp_path):
    job, ref = big_job
    out = tmp_path / "pybig.h5"
    journal = Path(str(out) + ".journal")
    code, _, before = kill_midway([sys.executable, "-c", PY_RUN, str(job), str(out)], journal,
                                  env=python_env())
    assert code == -signal.SIGKILL
    r = cli("run", str(job), "-o", str(out), "-j", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    computed = int(r.stderr.split("(")[1].split()[0])  # "... (N computed now ..."
    assert computed <= BIG_CASES - before + 1
    assert_same_cube(ref, out)


def test_keyboard_interrupt_leaves_a_resumable_journal(gw, big_job, tmp_path):
    """SIGINT in a Python process running guideway.run: KeyboardInterrupt after the running cases
    finish and the journal is flushed (no lock left), then guideway.run resumes to the CLI cube."""
    job, ref = big_job
    out = tmp_path / "pybig.h5"
    journal = Path(str(out) + ".journal")
    code, err, before = kill_midway([sys.executable, "-c", PY_RUN, str(job), str(out)], journal,
                                    env=python_env(), sig=signal.SIGINT)
    # an uncaught KeyboardInterrupt ends Python by SIGINT (exit -2) after its traceback
    assert code == -signal.SIGINT and "KeyboardInterrupt" in err, err
    assert not out.exists()  # interrupted: no cube yet, the journal holds the results
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".lock")]
    _, records = read_journal(journal)  # every record whole: flushed, none torn
    assert len(records) >= before
    seen = []
    gw.run(job, output=out, progress=lambda f, x, p: seen.append(f))
    assert seen[0] == len(records)
    assert_same_cube(ref, out)
