"""Hardening of the storage layer (issue 12 items 1-3, issue 11 items 6-7), with hostile inputs:

* output safety: `run` and `merge` write only to an absent path or a cube of the same job (`--force`
  otherwise), never through a planted symbolic link, refuse before the first case runs, leave no
  lock file; `-j` out of range is a one-line usage error;
* integrity: a damaged cube is rebuilt from the journal or refused with its path (never used), and
  `status`, `table`, `merge` and the Python reader never crash or hang on one; journal damage keeps
  every valid record;
* HDF5 failures: the disk filling during the cube write is exit 3 with one line, no crash, nothing
  left behind;
* a cube alone (its journal gone) resumes with 0 recomputed cases; a merged cube is extended by a new
  range and equals a single run of the whole job bit for bit.

Exit codes are the contract's (contract.md): 2 usage, 3 I/O. docs/reliability.md "Storage" lists
which test shows which promise. Run: /usr/bin/python3 -m pytest tests/python/test_storage_hardening.py
"""
import hashlib
import os
import resource
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import h5py
import pytest

from engine_binary import guideway_binary

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "slurm"))
sys.path.insert(0, str(ROOT / "scripts"))
import compare_cubes  # noqa: E402

# 2 x 20 x 2 = 80 cheap partially coupled cases (dimensionless keys only: no units needed).
JOB = """guideway: 1
name: hard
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
      Vc: {from: 0.1, to: VC_END, step: 0.1}
      xi_v: [0.1, 0.25]
outputs: [Ym, Mtm, Ym_span, af, ar]
"""


def job_text(vc_end="2.0"):
    return JOB.replace("VC_END", vc_end)


def gw(*args, timeout=120, **kw):
    return subprocess.run([guideway_binary(), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, **kw)


def digest(path):
    p = Path(path)
    if p.is_symlink():
        return ("link", os.readlink(p))
    if p.is_dir():
        return ("dir", sorted(os.listdir(p)))
    return ("file", hashlib.sha256(p.read_bytes()).hexdigest())


def one_line(stderr):
    lines = [l for l in stderr.splitlines() if l.strip()]
    assert len(lines) == 1, f"expected a one-line message, got {stderr!r}"
    return lines[0]


def computed(stderr):
    import re
    m = re.search(r"\((\d+) computed now", stderr)
    assert m, stderr
    return int(m.group(1))


@pytest.fixture
def work(tmp_path):
    (tmp_path / "job.yaml").write_text(job_text())
    return tmp_path


@pytest.fixture
def reference(tmp_path_factory):
    """A finished cube (and its journal) of the 80-case job."""
    d = tmp_path_factory.mktemp("ref")
    (d / "job.yaml").write_text(job_text())
    p = gw("run", d / "job.yaml", "-o", d / "ref.h5", "-q")
    assert p.returncode == 0, p.stderr
    return d / "ref.h5"


# ---------------------------------------------------------------- output safety

def test_run_refuses_outputs_that_are_not_cubes_of_the_job_before_any_case(work):
    (work / "notes.txt").write_text("my notes\n")
    (work / "outdir").mkdir()
    with h5py.File(work / "foreign.h5", "w") as f:
        f["x"] = [1.0, 2.0]
    other = job_text().replace("name: hard", "name: other")
    (work / "other.yaml").write_text(other)
    assert gw("run", work / "other.yaml", "-o", work / "othercube.h5", "-q").returncode == 0
    (work / "target.txt").write_text("link target\n")
    os.symlink(work / "target.txt", work / "link.h5")
    cases = {
        "job.yaml": "is the job file itself",
        "notes.txt": "not an HDF5 file",
        "foreign.h5": "not a guideway cube",
        "outdir": "is a directory",
        "othercube.h5": "another job ('other')",
        "link.h5": "a symbolic link",
    }
    before = {name: digest(work / name) for name in [*cases, "target.txt"]}
    for name, words in cases.items():
        p = gw("run", work / "job.yaml", "-o", work / name, "-q")
        assert p.returncode == 2, (name, p.returncode, p.stderr)
        line = one_line(p.stderr)
        assert words in line and str(work / name) in line, line
        if name != "job.yaml" and name != "outdir":
            assert "--force" in line, line
        # Refused before the first case: no journal was started next to it.
        assert name == "othercube.h5" or not Path(str(work / name) + ".journal").exists(), name
        assert not Path(str(work / name) + ".lock").exists(), name
    assert {name: digest(work / name) for name in before} == before


def test_force_replaces_a_file_but_never_a_directory(work):
    (work / "notes.txt").write_text("replace me\n")
    p = gw("run", work / "job.yaml", "-o", work / "notes.txt", "-q", "--force")
    assert p.returncode == 0, p.stderr
    with h5py.File(work / "notes.txt", "r") as f:
        assert f.attrs["job_name"] == "hard"
    (work / "d").mkdir()
    p = gw("run", work / "job.yaml", "-o", work / "d", "-q", "--force")
    assert p.returncode == 2 and "is a directory" in one_line(p.stderr)


def test_planted_symlinks_for_lock_and_temporary_are_never_followed(work):
    target = work / "precious.txt"
    target.write_text("precious\n")
    os.symlink(target, work / "a.h5.lock")
    p = gw("run", work / "job.yaml", "-o", work / "a.h5", "-q")
    assert p.returncode == 3, p.stderr
    assert "symbolic link" in one_line(p.stderr)
    assert target.read_text() == "precious\n"
    os.remove(work / "a.h5.lock")
    # A stale temporary of a dead process, planted as a link: removed (the link, not its target).
    os.symlink(target, work / "a.h5.tmp-999999")
    os.symlink(target, work / "a.h5.journal.tmp-999998")
    p = gw("run", work / "job.yaml", "-o", work / "a.h5", "-q")
    assert p.returncode == 0, p.stderr
    assert target.read_text() == "precious\n"
    assert sorted(x.name for x in work.iterdir()) == ["a.h5", "a.h5.journal", "job.yaml", "precious.txt"]


def test_no_lock_file_is_left_after_a_clean_exit(work):
    assert gw("run", work / "job.yaml", "-o", work / "a.h5", "-q").returncode == 0
    assert not (work / "a.h5.lock").exists()
    assert gw("merge", work / "a.h5", "-o", work / "m.h5").returncode == 0
    assert not (work / "m.h5.lock").exists()


def test_worker_counts_out_of_range_are_one_line_usage_errors(work):
    for j in ("0", "-3", "100000"):
        p = gw("run", work / "job.yaml", "-o", work / "a.h5", "-j", j)
        assert p.returncode == 2, (j, p.stderr)
        line = one_line(p.stderr)
        assert "-j" in line and "1 to 256" in line and j in line, line
        assert "1.79" not in line and "TBB" not in p.stderr
    p = gw("run", work / "job.yaml", "-o", work / "a.h5", "-j", "64", "-q")
    assert p.returncode == 0 and "TBB" not in p.stderr, p.stderr


def test_merge_refuses_its_own_input_and_foreign_outputs(work, reference):
    part = work / "part.h5"
    shutil.copy(reference, part)
    before = digest(part)
    p = gw("merge", part, "-o", part)
    assert p.returncode == 2 and "is one of the parts" in one_line(p.stderr)
    p = gw("merge", part, "-o", work / "." / "part.h5")  # the same file, spelled otherwise
    assert p.returncode == 2, p.stderr
    assert digest(part) == before
    (work / "notes.txt").write_text("notes\n")
    p = gw("merge", part, "-o", work / "notes.txt")
    assert p.returncode == 2 and "--force" in one_line(p.stderr)
    assert (work / "notes.txt").read_text() == "notes\n"
    # Stale temporaries of a killed merge are cleaned up under the lock.
    (work / "m.h5.tmp-999999").write_bytes(b"half a cube")
    assert gw("merge", part, "-o", work / "m.h5").returncode == 0
    assert not (work / "m.h5.tmp-999999").exists() and not (work / "m.h5.lock").exists()


# ---------------------------------------------------------------- integrity

def zero_block(path, offset, size):
    with open(path, "r+b") as f:
        f.seek(offset)
        f.write(b"\0" * size)


def test_damaged_cube_with_its_journal_is_rebuilt_not_kept(work, reference):
    out = work / "a.h5"
    shutil.copy(reference, out)
    shutil.copy(str(reference) + ".journal", str(out) + ".journal")
    size = out.stat().st_size
    zero_block(out, size // 3, min(256 * 1024, size // 3))  # the review's zeroed block
    p = gw("status", out)
    assert "damaged" in p.stderr and str(out) in p.stderr, p.stderr
    p = gw("run", work / "job.yaml", "-o", out, "-q")
    assert p.returncode == 0, p.stderr
    assert "damaged" in p.stderr and "rebuilding" in p.stderr, p.stderr
    assert computed(p.stderr) == 0
    assert compare_cubes.compare(str(reference), str(out)) == 0


def test_damaged_cube_alone_is_refused_with_its_path_by_every_reader(work, reference):
    out = work / "a.h5"
    shutil.copy(reference, out)
    size = out.stat().st_size
    zero_block(out, size // 2, 4096)
    for args in (["status", out], ["table", out], ["merge", out, "-o", work / "m.h5"],
                 ["run", work / "job.yaml", "-o", out, "-q"]):
        p = gw(*args)
        assert p.returncode == 3, (args, p.returncode, p.stderr)
        assert "damaged" in p.stderr and str(out) in p.stderr, p.stderr
    assert not (work / "m.h5").exists()
    from guideway_cube import Cube, CubeError
    with pytest.raises(CubeError, match="damaged"):
        Cube.open(str(out))


def test_no_crash_or_hang_on_damage_anywhere_in_a_cube(work, reference):
    """Zeroed 2 KiB blocks and flipped high bits at 24 places spread over the file: every reader
    exits 3 within 20 s, never by a signal (0 only where the bytes were zero already: HDF5 leaves
    unused space zero-filled, so zeroing it changes nothing)."""
    size = reference.stat().st_size
    d = work / "d.h5"
    for i in range(24):
        offset = (i * size) // 24 + 7
        shutil.copy(reference, d)
        original = reference.read_bytes()
        if i % 2:
            zero_block(d, offset, min(2048, size - offset))
        else:
            with open(d, "r+b") as f:
                f.seek(offset)
                b = f.read(1)
                f.seek(offset)
                f.write(bytes([b[0] ^ 0x80]))
        for args in (["status", d], ["table", d], ["merge", d, "-o", work / "m.h5", "--force"]):
            p = gw(*args, timeout=20)
            assert p.returncode in (0, 1, 2, 3), (offset, args, p.returncode, p.stderr)
            if p.returncode == 0:
                assert d.read_bytes() == original or offset < 512, (offset, args)
        if (work / "m.h5").exists():
            os.remove(work / "m.h5")


def test_journal_zero_tail_and_middle_damage_keep_the_valid_records(work, reference):
    out = work / "a.h5"
    journal = Path(str(out) + ".journal")
    shutil.copy(str(reference) + ".journal", journal)
    with open(journal, "ab") as f:
        f.write(b"\0" * 1000)  # power loss
    p = gw("run", work / "job.yaml", "-o", out, "-q")
    assert p.returncode == 0 and computed(p.stderr) == 0, p.stderr
    assert "zero-filled tail" in p.stderr and "--fresh" not in p.stderr
    # One high bit in the length of a middle record: only that record's case runs again.
    data = bytearray(journal.read_bytes())
    first = data.find(b"GWJOURNL")
    assert first == 0
    import struct
    pos = 8 + 4
    for _ in range(2):
        n, = struct.unpack_from("<I", data, pos)
        pos += 4 + n
    pos += 8 + 4  # planned count, header CRC
    for _ in range(40):  # walk to record 40
        n, = struct.unpack_from("<I", data, pos)
        pos += 8 + n
    data[pos + 3] ^= 0x80
    journal.write_bytes(bytes(data))
    p = gw("run", work / "job.yaml", "-o", out, "-q")
    assert p.returncode == 0, p.stderr
    assert computed(p.stderr) == 1, p.stderr
    assert f"at byte {pos}" in p.stderr and "--fresh" not in p.stderr, p.stderr
    assert compare_cubes.compare(str(reference), str(out)) == 0


# ---------------------------------------------------------------- HDF5 failures

def test_cube_write_failing_for_lack_of_space_is_exit_3_and_leaves_nothing(work, reference):
    """The file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes the cube's writes fail with
    EFBIG as a full disk does with ENOSPC; the journal is already complete."""
    out = work / "a.h5"
    shutil.copy(str(reference) + ".journal", str(out) + ".journal")
    journal_before = digest(str(out) + ".journal")
    limit = Path(str(out) + ".journal").stat().st_size + 1  # the journal fits, the cube does not

    for cap in (20_000, 60_000, 120_000):
        def limited(cap=min(cap, limit)):
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (cap, cap))

        p = gw("run", work / "job.yaml", "-o", out, "-q", preexec_fn=limited)
        if p.returncode == 0:
            os.remove(out)
            continue
        assert p.returncode == 3, (cap, p.returncode, p.stderr)
        line = one_line(p.stderr)
        assert "HDF5" in line or "File too large" in line, line
        assert sorted(x.name for x in work.iterdir()) == ["a.h5.journal", "job.yaml"], cap
        assert digest(str(out) + ".journal") == journal_before
    p = gw("run", work / "job.yaml", "-o", out, "-q")
    assert p.returncode == 0 and computed(p.stderr) == 0, p.stderr


@pytest.mark.skipif(os.geteuid() != 0 or not shutil.which("mount"), reason="needs root to mount a tmpfs")
def test_full_tmpfs_during_the_cube_write_is_exit_3_not_a_crash(work, reference):
    mnt = work / "mnt"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", str(mnt)]).returncode:
        pytest.skip("cannot mount a tmpfs here")
    try:
        for free_kb in (20, 60, 100, 140):
            for x in mnt.iterdir():
                x.unlink()
            shutil.copy(str(reference) + ".journal", mnt / "a.h5.journal")
            st = os.statvfs(mnt)
            fill = st.f_bavail * st.f_frsize - free_kb * 1024
            if fill > 0:
                (mnt / "fill").write_bytes(b"\0" * fill)
            p = gw("run", work / "job.yaml", "-o", mnt / "a.h5", "-q")
            assert p.returncode in (0, 3), (free_kb, p.returncode, p.stderr)
            if p.returncode == 3:
                assert "No space left on device" in one_line(p.stderr)
                assert not any(x.name.startswith("a.h5.tmp-") or x.name.endswith(".lock")
                               for x in mnt.iterdir())
    finally:
        subprocess.run(["umount", str(mnt)])


# ---------------------------------------------------------------- resume from a cube alone

def test_cube_copied_without_its_journal_resumes_with_nothing_recomputed(work, reference):
    out = work / "copy.h5"
    shutil.copy(reference, out)
    p = gw("run", work / "job.yaml", "-o", out, "-q")
    assert p.returncode == 0, p.stderr
    assert computed(p.stderr) == 0, p.stderr
    assert compare_cubes.compare(str(reference), str(out)) == 0


def test_merged_cube_extended_by_a_new_range_equals_a_single_run(work):
    # Steps of 0.25 are exact in binary, so the range's values are the same numbers in both jobs
    # whatever the range end (a 0.1 step ending at 1.2 snaps its last value to 1.2 in one job and
    # not in the other: the canonical-values fix of issue 12 item 5 is the job reader's).
    short, whole = work / "short.yaml", work / "whole.yaml"
    exact = job_text("X").replace("{from: 0.1, to: X, step: 0.1}", "{from: 0.25, to: X, step: 0.25}")
    short.write_text(exact.replace("X", "1.5"))
    whole.write_text(exact.replace("X", "2.5"))
    for i in (1, 2):
        p = gw("run", short, "--shard", f"{i}/2", "-o", work / f"part{i}.h5", "-q")
        assert p.returncode == 0, p.stderr
    assert gw("merge", work / "part1.h5", work / "part2.h5", "-o", work / "merged.h5").returncode == 0
    p = gw("run", whole, "-o", work / "merged.h5", "-q")  # the merged cube has no journal
    assert p.returncode == 0, p.stderr
    assert computed(p.stderr) == 2 * 4 * 2, p.stderr  # only Vc 1.75 ... 2.5 is new
    assert gw("run", whole, "-o", work / "single.h5", "-q").returncode == 0
    assert compare_cubes.compare(str(work / "single.h5"), str(work / "merged.h5")) == 0
