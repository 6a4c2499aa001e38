"""`guideway slurm`: the generated submission script, checked without a Slurm cluster.

What is checked (docs/scale-out.md, issue 6 items 3-4): the script submits a job array of the
shards not yet complete (`--array=`), each task running `guideway run JOB --shard
$SLURM_ARRAY_TASK_ID/N -j C --quiet` with absolute paths, and a merge job with
`--dependency=afterok:<array id>` captured by `sbatch --parsable`; regenerating after some parts
are complete lists only the others; a bad job or bad options exit 2 with a message. The script
is then executed with an `sbatch` stand-in that runs each submitted batch script at once (array
tasks one by one, in reverse order), so the shard and merge commands it generated are exercised
for real; the real-cluster run of the same script is tests/slurm/run_slurm_test.sh.
Run: /usr/bin/python3 -m pytest tests/python/test_slurm_script.py
"""
import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDEWAY = Path(os.environ.get("GUIDEWAY_BINARY", ROOT / "build" / "release" / "guideway"))
SMOKE = ROOT / "sweeps" / "slurm-smoke.yaml"
SMOKE_CASES = 96
sys.path.insert(0, str(ROOT / "tests" / "slurm"))
import compare_cubes  # noqa: E402

pytestmark = pytest.mark.skipif(not GUIDEWAY.exists(), reason=f"no guideway binary at {GUIDEWAY}")


def slurm(*args, cwd, check=True):
    p = subprocess.run([str(GUIDEWAY), "slurm", *map(str, args)], capture_output=True, text=True,
                       cwd=cwd)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def bash_syntax_ok(text, tmp_path):
    f = tmp_path / "syntax-check.sh"
    f.write_text(text)
    return subprocess.run(["bash", "-n", str(f)], capture_output=True, text=True)


def heredoc(text, delimiter):
    m = re.search(rf"<<'{delimiter}'\n(.*?)\n{delimiter}\n", text, re.S)
    assert m, f"no heredoc {delimiter} in script"
    return m.group(1)


def test_script_submits_array_of_shards_then_afterok_merge(tmp_path):
    text = slurm(SMOKE, "--tasks", 3, "--cpus-per-task", 4, "--partition", "debug", "--time",
                 "0:10:00", cwd=tmp_path).stdout
    assert bash_syntax_ok(text, tmp_path).returncode == 0
    gw = str(GUIDEWAY.resolve())
    job = str(SMOKE.resolve())
    out = tmp_path / "results" / "slurm-smoke.h5"

    assert re.search(r"^array_id=\$\(sbatch --parsable --array=1-3 ", text, re.M), text
    shards = heredoc(text, "GUIDEWAY_SHARDS")
    assert "#SBATCH --cpus-per-task=4" in shards
    assert "#SBATCH --partition=debug" in shards
    assert "#SBATCH --time=0:10:00" in shards
    assert (f"'{gw}' run '{job}' --shard \"$SLURM_ARRAY_TASK_ID/3\" -j 4 --quiet") in shards
    assert f"-o '{tmp_path}/results/slurm-smoke.part-'\"$SLURM_ARRAY_TASK_ID\"'-of-3.h5'" in shards
    assert "array_id=${array_id%%;*}" in text  # --parsable may print "id;cluster"

    assert re.search(r'^merge_id=\$\(sbatch --parsable --dependency=afterok:"\$array_id" '
                     r'--kill-on-invalid-dep=yes ', text, re.M), text
    merge = heredoc(text, "GUIDEWAY_MERGE")
    assert "#SBATCH --cpus-per-task=1" in merge
    parts = re.findall(r"'([^']*\.part-\d-of-3\.h5)'", merge)
    assert parts == [str(tmp_path / "results" / f"slurm-smoke.part-{i}-of-3.h5") for i in (1, 2, 3)]
    assert merge.rstrip().endswith(f"-o '{out}'")
    assert merge.startswith("#!/bin/bash\n") and f"exec '{gw}' merge" in merge
    # Jobs run where the script was generated, logs next to the output.
    assert f"--chdir='{tmp_path}'" in text
    assert f"--output='{tmp_path}/results/slurm-logs/slurm-smoke-shard-%a-of-3-%A.out'" in text


def test_script_file_options_and_extra_sbatch_lines(tmp_path):
    script = tmp_path / "sub" / "go.sh"
    p = slurm(SMOKE, "--tasks", 8, "--script", script, "-o", "cubes/all.h5", "--max-running", 2,
              "--sbatch-option=--mem=1G", "--sbatch-option=--account=proj", cwd=tmp_path)
    assert p.stdout == ""
    assert "8 of 8 shards to run" in p.stderr
    assert os.stat(script).st_mode & stat.S_IXUSR
    text = script.read_text()
    assert "--array=1-8%2 " in text
    assert "-j 2 --quiet" in text  # default --cpus-per-task 2
    assert text.count("#SBATCH --mem=1G") == 2 and text.count("#SBATCH --account=proj") == 2
    assert f"-o '{tmp_path}/cubes/all.h5'" in text
    assert f"'{tmp_path}/cubes/all.part-8-of-8.h5'" in text


def test_paths_with_spaces_and_quotes_are_quoted(tmp_path):
    d = tmp_path / "my jobs's dir"
    d.mkdir()
    job = d / "smoke.yaml"
    shutil.copy(SMOKE, job)
    text = slurm(job, "--tasks", 2, cwd=d).stdout
    assert bash_syntax_ok(text, tmp_path).returncode == 0
    assert "'" + str(job).replace("'", "'\\''") + "'" in text


def test_regenerated_script_lists_only_incomplete_shards(tmp_path):
    results = tmp_path / "results"
    for i in (1, 3):
        r = subprocess.run([str(GUIDEWAY), "run", str(SMOKE), "--shard", f"{i}/4", "--quiet"],
                           cwd=tmp_path, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    assert (results / "slurm-smoke.part-1-of-4.h5").exists()
    text = slurm(SMOKE, "--tasks", 4, cwd=tmp_path).stdout
    assert "--array=2,4 " in text
    assert "Shards not yet complete when generated: 2,4 (of 1-4)" in text

    # A part's journal counts even without its cube (a run killed before writing the cube) ...
    (results / "slurm-smoke.part-1-of-4.h5").unlink()
    assert "--array=2,4 " in slurm(SMOKE, "--tasks", 4, cwd=tmp_path).stdout
    # ... and its cube without the journal; with neither, the shard is run again.
    os.unlink(results / "slurm-smoke.part-3-of-4.h5.journal")
    assert "--array=2,4 " in slurm(SMOKE, "--tasks", 4, cwd=tmp_path).stdout
    os.unlink(results / "slurm-smoke.part-1-of-4.h5.journal")
    assert "--array=1-2,4 " in slurm(SMOKE, "--tasks", 4, cwd=tmp_path).stdout
    # Parts of another sharding (N=2) do not count for N=4.
    assert "--array=1-4 " in slurm(SMOKE, "--tasks", 4, "-o", tmp_path / "x" / "slurm-smoke.h5",
                                   cwd=tmp_path).stdout


def test_script_runs_shards_and_merge_to_the_single_machine_cube(tmp_path):
    """Executes the generated script with an sbatch stand-in that runs every batch script now."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    log = tmp_path / "sbatch.log"
    # Records its arguments; runs an --array job's tasks in reverse order, then prints an id.
    (bin_dir / "sbatch").write_text(f"""#!/bin/bash
set -eu
script=$(mktemp)
cat >"$script"
echo "$*" >>'{log}'
n=$(($(wc -l <'{log}')))
array=""
for a in "$@"; do case "$a" in --array=*) array=${{a#--array=}};; esac; done
if [ -n "$array" ]; then
  for t in $(for r in $(echo "${{array%%%*}}" | tr ',' ' '); do seq ${{r%-*}} ${{r#*-}}; done | sort -rn); do
    SLURM_ARRAY_TASK_ID=$t SLURM_CPUS_PER_TASK=1 bash "$script" >&2
  done
else
  bash "$script" >&2
fi
echo "$((100 + n));testcluster"
""")
    (bin_dir / "sbatch").chmod(0o755)
    script = tmp_path / "go.sh"
    slurm(SMOKE, "--tasks", 3, "--cpus-per-task", 1, "--script", script, cwd=tmp_path)
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")
    p = subprocess.run(["bash", str(script)], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert "shard array job 101 (shards 1-3 of 3)" in p.stdout
    assert "merge job 102 -> " in p.stdout
    calls = log.read_text().splitlines()
    assert calls[0].startswith("--parsable --array=1-3 ")
    assert calls[1].startswith("--parsable --dependency=afterok:101 --kill-on-invalid-dep=yes ")

    local = tmp_path / "local.h5"
    r = subprocess.run([str(GUIDEWAY), "run", str(SMOKE), "-j", "2", "--quiet", "-o", str(local)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert compare_cubes.compare(str(tmp_path / "results" / "slurm-smoke.h5"), str(local)) == 0

    # Every shard complete now: the regenerated script submits the merge alone, no dependency.
    text = slurm(SMOKE, "--tasks", 3, cwd=tmp_path).stdout
    assert "--array=" not in text and "--dependency" not in text
    assert "Every shard was complete when this script was generated" in text
    assert re.search(r"^merge_id=\$\(sbatch --parsable --job-name=", text, re.M)


def test_bad_job_is_exit_2_with_its_location(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("guideway: 1\nname: bad\nstudy: response\nsolver: partial\nfixed:\n  Vc: -1\n")
    p = slurm(bad, "--tasks", 2, cwd=tmp_path, check=False)
    assert p.returncode == 2
    assert re.search(r"bad\.yaml:6:\d+: fixed\.Vc: .*> 0", p.stderr), p.stderr
    assert p.stdout == ""


@pytest.mark.parametrize("args, message", [
    (["--tasks", str(SMOKE_CASES + 1)], f"more than the job's {SMOKE_CASES} cases"),
    (["--tasks", "0"], "--tasks"),
    (["--tasks", "2", "--time", "1h"], "expected a Slurm time limit"),
    (["--tasks", "2", "--partition", "a b"], "expected partition name"),
    (["--tasks", "2", "--sbatch-option=mem=1G"], "expected one long sbatch option"),
    ([], "--tasks is required"),
])
def test_bad_options_are_exit_2_with_a_message(tmp_path, args, message):
    p = slurm(SMOKE, *args, cwd=tmp_path, check=False)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr, p.stderr


def test_help_has_an_example(tmp_path):
    p = subprocess.run([str(GUIDEWAY), "slurm", "--help"], capture_output=True, text=True)
    assert p.returncode == 0
    assert "Example:" in p.stdout and "--tasks 8" in p.stdout and "docs/scale-out.md" in p.stdout


HOSTILE_NAMES = ["dir $(touch PWNED_dollar)", "tick `touch PWNED_tick`", "q'uo\"te", "sp  ace;&|<>*?", "back\\slash $HOME"]


@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_hostile_paths_are_never_run_by_the_shell(tmp_path, name):
    """Hardening issue 12, item 6: `$(...)`, backticks, quotes, spaces and metacharacters in the
    working directory, the job path, the -o path and the guideway binary path are single-quoted:
    the generated script and its batch scripts, run with bash and stand-ins for sbatch and
    guideway, pass every path through literally and execute nothing from them."""
    work = tmp_path / name
    work.mkdir()
    job = work / ("job " + name + ".yaml")
    shutil.copy(SMOKE, job)
    out = work / ("out " + name) / "cube.h5"
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    calls = tmp_path / "calls"
    calls.mkdir()
    # sbatch stand-in: keeps each batch script and prints an id; guideway stand-in: records argv.
    (bin_dir / "sbatch").write_text(f"""#!/bin/bash
set -eu
n=$(ls '{calls}' | wc -l)
cat >'{calls}'/batch-$n.sh
printf '%s\\n' "$@" >'{calls}'/sbatch-args-$n
echo $((1000 + n))
""")
    fake_gw = work / ("fake guideway " + name)
    fake_gw.write_text(f"""#!/bin/bash
printf '%s\\n' "$@" >>'{calls}'/guideway-argv
""")
    for f in (bin_dir / "sbatch", fake_gw):
        f.chmod(0o755)
    script = tmp_path / "go.sh"
    p = slurm(job, "--tasks", 2, "-o", out, "--script", script, "--guideway", fake_gw, cwd=work)
    text = script.read_text()
    assert bash_syntax_ok(text, tmp_path).returncode == 0
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")
    r = subprocess.run(["bash", str(script)], cwd=work, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert f"-> {out}" in r.stdout  # the echo prints the path literally
    batches = sorted(calls.glob("batch-*.sh"))
    assert len(batches) == 2
    for b in batches:
        assert subprocess.run(["bash", "-n", str(b)]).returncode == 0
        rb = subprocess.run(["bash", str(b)], cwd=work, env=dict(env, SLURM_ARRAY_TASK_ID="1"),
                            capture_output=True, text=True, timeout=60)
        assert rb.returncode == 0, rb.stderr
    argv = (calls / "guideway-argv").read_text().split("\n")
    assert str(job) in argv and str(out) in argv
    assert str(out.parent / "cube.part-1-of-2.h5") in argv and str(out.parent / "cube.part-2-of-2.h5") in argv
    sbatch_args = "\n".join(f.read_text() for f in calls.glob("sbatch-args-*"))
    assert f"--chdir={work}" in sbatch_args
    # Nothing was executed from a name: no PWNED file anywhere under the test directory or in cwd.
    assert not [f for f in tmp_path.rglob("PWNED*")], list(tmp_path.rglob("PWNED*"))
    assert not list(Path.cwd().glob("PWNED*"))


@pytest.mark.parametrize("bad", ["new\nline", "tab\there", "cr\rhere"])
def test_control_characters_in_paths_are_refused(tmp_path, bad):
    d = tmp_path / bad
    d.mkdir()
    job = d / "job.yaml"
    shutil.copy(SMOKE, job)
    p = slurm(job, "--tasks", 2, cwd=tmp_path, check=False)
    assert p.returncode == 2, p.stderr
    assert "contains a control character" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    p = slurm(SMOKE, "--tasks", 2, "-o", d / "x.h5", cwd=tmp_path, check=False)
    assert p.returncode == 2 and "the output path (-o)" in p.stderr
    p = slurm(SMOKE, "--tasks", 2, "--sbatch-option=--mem=1G\n#SBATCH --x", cwd=tmp_path, check=False)
    assert p.returncode == 2
