"""Scale-out without a scheduler: shards, resume after SIGKILL, merge (issue 6's "must show").

Contract (contract.md, `guideway run --shard I/N` and `guideway merge`): the shards of a job can run
in any order, on any machines; a shard killed mid-run resumes when re-run, never recomputing a
finished case; the merge of all parts is the cube one machine writes (`-j 2`), dataset by dataset,
bit for bit; parts of different jobs are refused, and an incomplete set is reported as such.
Tests run the real binary (GUIDEWAY_BINARY, default build/release/guideway) on real HDF5 files.
Run: /usr/bin/python3 -m pytest tests/python/test_scale_out.py
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDEWAY = Path(os.environ.get("GUIDEWAY_BINARY", ROOT / "build" / "release" / "guideway"))
SMOKE = ROOT / "sweeps" / "slurm-smoke.yaml"
sys.path.insert(0, str(ROOT / "tests" / "slurm"))
import compare_cubes  # noqa: E402

pytestmark = pytest.mark.skipif(not GUIDEWAY.exists(), reason=f"no guideway binary at {GUIDEWAY}")

# A job slow enough (about 2 s per shard of 4 with -j 1) that a shard can be SIGKILLed while it
# computes; shared with tests/slurm/run_slurm_test.sh.
SLOW_JOB = ROOT / "tests" / "slurm" / "kill-test.yaml"
SLOW_SHARDS = 4
SLOW_CASES = 3 * 400 * 2


def gw(*args, check=True, **kwargs):
    p = subprocess.run([str(GUIDEWAY), *map(str, args)], capture_output=True, text=True, **kwargs)
    if check and p.returncode not in (0,):
        raise AssertionError(f"guideway {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p


def part(out_dir, name, i, n):
    return out_dir / f"{name}.part-{i}-of-{n}.h5"


def status_counts(path):
    """(done, failed, pending) from `guideway status` (journal when present, else cube)."""
    p = gw("status", path)
    m = re.search(r"(\d+) done, (\d+) failed, (\d+) pending", p.stdout)
    assert m, f"unexpected status output: {p.stdout!r}"
    return tuple(int(x) for x in m.groups())


def run_shard_and_kill(job, out, shard, min_journal_bytes=20000, timeout=60.0):
    """Starts `run --shard`, SIGKILLs it once its journal has grown past min_journal_bytes."""
    journal = Path(str(out) + ".journal")
    proc = subprocess.Popen(
        [str(GUIDEWAY), "run", str(job), "--shard", shard, "-j", "1", "--quiet", "-o", str(out)],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < timeout:
            if journal.exists() and journal.stat().st_size >= min_journal_bytes:
                break
            if proc.poll() is not None:
                break
            time.sleep(0.005)
        finished_early = proc.poll() is not None
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
        proc.stderr.close()
    return finished_early, proc.returncode


def test_shards_in_any_order_one_killed_merge_equals_single_machine(tmp_path):
    job = SLOW_JOB
    local = tmp_path / "local.h5"
    gw("run", job, "-j", "2", "--quiet", "-o", local)

    n = SLOW_SHARDS
    parts = [part(tmp_path, "kill-test", i, n) for i in range(1, n + 1)]
    owned = {i: len(range(i - 1, SLOW_CASES, n)) for i in range(1, n + 1)}  # i % N == I - 1

    # Shard 3 first, then shard 1 is SIGKILLed mid-run, then 4 and 2, then 1 again.
    gw("run", job, "--shard", f"3/{n}", "-j", "1", "--quiet", "-o", parts[2])
    early, rc = run_shard_and_kill(job, parts[0], f"1/{n}")
    assert not early, f"shard 1/{n} finished (exit {rc}) before it could be killed; job too fast"
    assert rc == -signal.SIGKILL
    done, failed, pending = status_counts(parts[0])
    assert 0 < done < owned[1] and failed == 0, (done, failed, pending)
    assert done + pending == owned[1]

    gw("run", job, "--shard", f"4/{n}", "-j", "1", "--quiet", "-o", parts[3])
    gw("run", job, "--shard", f"2/{n}", "-j", "1", "--quiet", "-o", parts[1])
    resumed = gw("run", job, "--shard", f"1/{n}", "-j", "1", "--quiet", "-o", parts[0])
    # Resuming computes only what the killed run had not journaled.
    m = re.search(r"(\d+) computed now", resumed.stderr)
    assert m, resumed.stderr
    assert int(m.group(1)) == owned[1] - done, (resumed.stderr, done)
    assert status_counts(parts[0]) == (owned[1], 0, 0)

    merged = tmp_path / "merged.h5"
    # Parts listed out of order: the merge places cells by case, not by argument order.
    p = gw("merge", parts[1], parts[3], parts[0], parts[2], "-o", merged, check=False)
    assert p.returncode == 0, p.stderr
    assert f"{SLOW_CASES} done, 0 failed, 0 pending" in p.stderr, p.stderr
    assert compare_cubes.compare(str(merged), str(local)) == 0


def test_merge_refuses_parts_of_different_jobs(tmp_path):
    other = tmp_path / "other.yaml"
    # Same name, sweep and sharding; one fixed parameter differs: a different job.
    other.write_text(SMOKE.read_text().replace("M: 0.5", "M: 0.6"))
    a = tmp_path / "a.part-1-of-2.h5"
    b = tmp_path / "b.part-2-of-2.h5"
    gw("run", SMOKE, "--shard", "1/2", "--quiet", "-o", a)
    gw("run", other, "--shard", "2/2", "--quiet", "-o", b)
    p = gw("merge", a, b, "-o", tmp_path / "merged.h5", check=False)
    assert p.returncode == 2, p.stderr
    assert "cannot merge parts of different jobs" in p.stderr, p.stderr
    assert str(a) in p.stderr and str(b) in p.stderr, p.stderr
    assert not (tmp_path / "merged.h5").exists()


def test_merge_of_an_incomplete_set_names_the_missing_cases(tmp_path):
    parts = [tmp_path / f"slurm-smoke.part-{i}-of-3.h5" for i in (1, 2, 3)]
    for i, path in enumerate(parts, start=1):
        gw("run", SMOKE, "--shard", f"{i}/3", "--quiet", "-o", path)
    p = gw("merge", parts[0], parts[2], "-o", tmp_path / "merged.h5", check=False)
    assert p.returncode != 0, p.stderr
    # Shard 2 of 3 owns 32 of the 96 cases (flat index i with i % 3 == 1).
    assert "32 missing" in p.stderr, p.stderr
    assert re.search(r"missing: case \S+ is in no part", p.stderr), p.stderr
    done, failed, pending = status_counts(tmp_path / "merged.h5")
    assert (done, failed, pending) == (64, 0, 32)


@pytest.mark.skipif(shutil.which("parallel") is None, reason="GNU parallel not installed")
def test_gnu_parallel_recipe_of_docs_scale_out(tmp_path):
    """docs/scale-out.md: `parallel guideway run job.yaml --shard {}/8 ::: $(seq 8)`, then merge."""
    p = subprocess.run(["parallel", "-j", "4", str(GUIDEWAY), "run", str(SMOKE), "--shard", "{}/8",
                        "-j", "1", "--quiet", ":::", *map(str, range(1, 9))],
                       cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    parts = sorted((tmp_path / "results").glob("slurm-smoke.part-*-of-8.h5"))
    assert len(parts) == 8
    merged = tmp_path / "results" / "slurm-smoke.h5"
    gw("merge", *parts, "-o", merged)
    local = tmp_path / "local.h5"
    gw("run", SMOKE, "-j", "2", "--quiet", "-o", local)
    assert compare_cubes.compare(str(merged), str(local)) == 0
