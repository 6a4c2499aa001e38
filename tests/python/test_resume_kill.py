"""Resumability of `guideway run` (contract.md: "Re-running the same command resumes: finished
cases are never recomputed"). The real binary is killed with SIGKILL at 10 seeded-random moments
of a run of a few thousand cheap cases and resumed each time; the final cube must equal an
uninterrupted run bit for bit and the journal must hold no case twice. Also: exit codes of the
I/O failures (output directory, lock), merge of shards, and the journal format."""
import fcntl
import hashlib
import os
import random
import signal
import struct
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from engine_binary import guideway_binary

ROOT = Path(__file__).resolve().parents[2]


# 2 x 1000 x 2 = 4000 cheap partially coupled cases.
JOB = """guideway: 1
name: killme
study: response
solver: partial
fixed:
  La: 0.0
  Lp: 0.0
  harmonics: 4
sweep:
  - grid:
      k: [1, 2]
      Vc: {linspace: [0.05, 2.5, 1000]}
  - zip:
      xi_m: [0.0, 0.02]
      M: [0.0, 0.1]
"""

SMALL_JOB = JOB.replace("{linspace: [0.05, 2.5, 1000]}", "{linspace: [0.1, 2.0, 20]}").replace(
    "name: killme", "name: small")


def run(args, **kw):
    return subprocess.run([guideway_binary(), *args], capture_output=True, text=True,
                          timeout=600, **kw)


def read_journal(path, tolerate_torn=False):
    """Parses OUT.h5.journal (docs/cube-format.md "Journal"): returns (header, [(id, status)])."""
    data = Path(path).read_bytes()
    assert data[:8] == b"GWJOURNL"
    pos = 8
    version, = struct.unpack_from("<I", data, pos)
    pos += 4
    assert version == 1

    def string(p):
        n, = struct.unpack_from("<I", data, p)
        return data[p + 4:p + 4 + n].decode(), p + 4 + n

    sha, pos = string(pos)
    fingerprint, pos = string(pos)
    planned, = struct.unpack_from("<Q", data, pos)
    pos += 8
    pos += 4  # header crc
    records = []
    import zlib
    while pos < len(data):
        length, crc = struct.unpack_from("<II", data, pos)
        payload = data[pos + 8:pos + 8 + length]
        if tolerate_torn and (len(payload) < length or pos + 8 > len(data)):
            break
        assert len(payload) == length, "torn record left in a journal after a clean run"
        assert zlib.crc32(payload) == crc
        kind = payload[0]
        assert kind == 1
        n, = struct.unpack_from("<I", payload, 1)
        case_id = payload[5:5 + n].decode()
        status = payload[5 + n]
        records.append((case_id, status))
        pos += 8 + length
    return {"sha": sha, "fingerprint": fingerprint, "planned": planned}, records


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = (obj.dtype, obj.shape, obj[()])
        f.visititems(visit)
    return out


def assert_same_datasets(a, b):
    da, db = datasets(a), datasets(b)
    assert sorted(da) == sorted(db)
    for name in da:
        ta, sa, va = da[name]
        tb, sb, vb = db[name]
        assert sa == sb and ta == tb, name
        if va.dtype.kind == "f":
            assert np.asarray(va).tobytes() == np.asarray(vb).tobytes(), name  # bit for bit
        else:
            assert np.array_equal(va, vb), name


@pytest.fixture(scope="module")
def job_file(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("kill")
    job = tmp / "killme.yaml"
    job.write_text(JOB)
    return job


@pytest.fixture(scope="module")
def reference(job_file):
    out = job_file.parent / "ref" / "killme.h5"
    t0 = time.monotonic()
    proc = run(["run", str(job_file), "-o", str(out), "-j", "2", "--quiet"])
    elapsed = time.monotonic() - t0
    assert proc.returncode == 0, proc.stderr
    return out, elapsed


def test_sigkill_at_random_moments_then_resume(job_file, reference):
    ref, elapsed = reference
    out = job_file.parent / "killed" / "killme.h5"
    rng = random.Random(20261213)
    kills = 0
    torn_warnings = 0
    journal = Path(str(out) + ".journal")
    for _ in range(10):
        remaining = 1.0
        if journal.exists():
            remaining = 1.0 - len(read_journal(journal, tolerate_torn=True)[1]) / 4000
        proc = subprocess.Popen([guideway_binary(), "run", str(job_file), "-o", str(out), "-j",
                                 "2", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        # A moment within the part of the run still to do (the journal makes later runs shorter).
        time.sleep(rng.uniform(0.0, 0.05 + elapsed * remaining))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        _, err = proc.communicate(timeout=120)
        torn_warnings += err.count("dropped a torn last record")
        assert proc.returncode in (0, -signal.SIGKILL), err
    assert kills >= 1
    print(f"reference run {elapsed:.3f} s; killed {kills} of 10 runs; {torn_warnings} torn records dropped")
    final = run(["run", str(job_file), "-o", str(out), "-j", "2", "--quiet"])
    assert final.returncode == 0, final.stderr
    assert_same_datasets(ref, out)
    header, records = read_journal(str(out) + ".journal")
    ids = [r[0] for r in records]
    assert len(ids) == len(set(ids)), "a case was recorded twice"
    assert len(ids) == 4000
    with h5py.File(out, "r") as f:
        assert header["sha"] == f.attrs["job_sha256"]
    leftovers = [p.name for p in out.parent.iterdir() if ".tmp-" in p.name]
    assert leftovers == []


def test_j1_and_j2_give_identical_cubes(tmp_path):
    job = tmp_path / "small.yaml"
    job.write_text(SMALL_JOB)
    for j in ("1", "2"):
        proc = run(["run", str(job), "-o", str(tmp_path / f"j{j}.h5"), "-j", j, "--quiet"])
        assert proc.returncode == 0, proc.stderr
    assert_same_datasets(tmp_path / "j1.h5", tmp_path / "j2.h5")


def test_rerun_recomputes_nothing_and_summary_says_so(tmp_path):
    job = tmp_path / "small.yaml"
    job.write_text(SMALL_JOB)
    out = tmp_path / "o.h5"
    first = run(["run", str(job), "-o", str(out)])
    assert first.returncode == 0
    assert "80 done, 0 failed, 0 pending of 80 (80 computed now" in first.stderr
    again = run(["run", str(job), "-o", str(out)])
    assert "(0 computed now" in again.stderr
    fresh = run(["run", str(job), "-o", str(out), "--fresh"])
    assert "(80 computed now" in fresh.stderr
    # Non-TTY: nothing but the one summary line.
    assert len(first.stderr.strip().splitlines()) == 1


def test_shards_merge_into_the_single_run_cube(tmp_path):
    job = tmp_path / "small.yaml"
    job.write_text(SMALL_JOB)
    whole = tmp_path / "whole.h5"
    assert run(["run", str(job), "-o", str(whole), "--quiet"]).returncode == 0
    parts = []
    for i in (1, 2, 3):
        proc = run(["run", str(job), "--shard", f"{i}/3", "--quiet"], cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        part = tmp_path / "results" / f"small.part-{i}-of-3.h5"
        assert part.exists()
        parts.append(str(part))
    merged = tmp_path / "merged.h5"
    proc = run(["merge", *parts, "-o", str(merged)])
    assert proc.returncode == 0, proc.stderr
    assert "0 missing, 0 duplicated" in proc.stderr
    assert_same_datasets(whole, merged)
    # A part missing: reported, exit 1, cube still written.
    proc = run(["merge", parts[0], parts[1], "-o", str(tmp_path / "partial.h5")])
    assert proc.returncode == 1
    assert "missing: case " in proc.stderr
    # The same part twice: duplicated ids reported.
    proc = run(["merge", parts[0], parts[0], "-o", str(tmp_path / "dup.h5")])
    assert "duplicated case ids" in proc.stderr and " 0 duplicated" not in proc.stderr


def test_merge_refuses_parts_of_different_jobs(tmp_path):
    a = tmp_path / "a.yaml"
    a.write_text(SMALL_JOB)
    b = tmp_path / "b.yaml"
    b.write_text(SMALL_JOB.replace("name: small", "name: other").replace("[0.1, 2.0, 20]",
                                                                          "[0.1, 2.0, 10]"))
    assert run(["run", str(a), "-o", str(tmp_path / "a.h5"), "--quiet"]).returncode == 0
    assert run(["run", str(b), "-o", str(tmp_path / "b.h5"), "--quiet"]).returncode == 0
    proc = run(["merge", str(tmp_path / "a.h5"), str(tmp_path / "b.h5"), "-o",
                str(tmp_path / "m.h5")])
    assert proc.returncode == 2
    assert "different jobs" in proc.stderr
    assert "a.h5" in proc.stderr and "b.h5" in proc.stderr
    assert not (tmp_path / "m.h5").exists()


def digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def test_unwritable_output_directory_is_exit_3_and_prior_results_untouched(tmp_path):
    job = tmp_path / "small.yaml"
    job.write_text(SMALL_JOB)
    results = tmp_path / "results"
    assert run(["run", str(job), "--quiet"], cwd=tmp_path).returncode == 0
    before = {p.name: digest(p) for p in results.iterdir()}
    (results / "blocker").write_text("a file where a directory should be\n")
    proc = run(["run", str(job), "-o", str(results / "blocker" / "x.h5"), "--quiet"], cwd=tmp_path)
    assert proc.returncode == 3
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "cannot create output directory" in proc.stderr
    if os.geteuid() != 0:  # root ignores permission bits
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        try:
            proc = run(["run", str(job), "-o", str(locked / "x.h5"), "--quiet"])
            assert proc.returncode == 3
        finally:
            locked.chmod(0o700)
    after = {p.name: digest(p) for p in results.iterdir() if p.name != "blocker"}
    assert after == before


def test_second_run_on_a_locked_output_is_exit_3_with_the_pid(tmp_path):
    job = tmp_path / "small.yaml"
    job.write_text(SMALL_JOB)
    out = tmp_path / "o.h5"
    lock = Path(str(out) + ".lock")
    with open(lock, "w") as holder:
        fcntl.flock(holder, fcntl.LOCK_EX | fcntl.LOCK_NB)
        holder.write("4242\n")
        holder.flush()
        proc = run(["run", str(job), "-o", str(out), "--quiet"])
    assert proc.returncode == 3
    assert f"another guideway run holds {lock} (pid 4242)" in proc.stderr
    assert not out.exists()


def test_sigint_exits_130_and_resumes(tmp_path, job_file):
    out = tmp_path / "int.h5"
    proc = subprocess.Popen([guideway_binary(), "run", str(job_file), "-o", str(out), "-j", "2",
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait until the journal holds some records, then interrupt.
    journal = Path(str(out) + ".journal")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not journal.exists() or journal.stat().st_size < 2000):
        time.sleep(0.005)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the run finished before the interrupt arrived")
    assert proc.returncode == 130, err
    assert "interrupted" in err
    assert not out.exists()
    proc = run(["run", str(job_file), "-o", str(out), "--quiet"])
    assert proc.returncode == 0
    status = run(["status", str(out)])
    assert "4000 done, 0 failed, 0 pending of 4000" in status.stdout
