"""Job files against the JSON schema and the engine's own validation (contract.md "Job file").

* every sweeps/*.yaml and tests/data/jobs/good-*.yaml is valid for the schema and for
  `guideway validate` (exit 0, "FILE: ok (N cases in D dimensions)");
* every tests/data/jobs/bad-*.yaml fails `guideway validate` with exit 2 and exactly the one-line
  message of its first line `# expect: LINE:COLUMN: KEY: MESSAGE` (prefixed by the file name);
* its second line `# schema: reject|accept|unparsable` says whether a schema can catch it
  (unknown keys, wrong types, empty lists, units of the wrong kind) or only the engine can
  (duplicate keys, zips of unequal length, cross-key rules).

Engine binary: $GUIDEWAY_BINARY, default build/release/guideway.
"""
import glob
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SCHEMA_PATH = ROOT / "schemas" / "job.schema.json"
JOBS = ROOT / "tests" / "data" / "jobs"
BINARY = Path(os.environ.get("GUIDEWAY_BINARY", ROOT / "build" / "release" / "guideway"))

GOOD = sorted(glob.glob(str(ROOT / "sweeps" / "*.yaml"))) + sorted(glob.glob(str(JOBS / "good-*.yaml")))
BAD = sorted(glob.glob(str(JOBS / "bad-*.yaml")))


@pytest.fixture(scope="module")
def validator():
    schema = json.loads(SCHEMA_PATH.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def need_binary():
    if not BINARY.exists():
        pytest.skip(f"engine half skipped: no guideway binary at {BINARY} (build it, or set GUIDEWAY_BINARY)")


def validate(path):
    return subprocess.run([str(BINARY), "validate", str(path)], capture_output=True, text=True, timeout=60)


def header(path):
    lines = Path(path).read_text().splitlines()
    expect = re.match(r"# expect: (.*)$", lines[0])
    schema = re.match(r"# schema: (reject|accept|unparsable)$", lines[1])
    assert expect and schema, f"{path}: first lines must be '# expect: ...' and '# schema: ...'"
    return expect.group(1), schema.group(1)


def test_there_are_examples():
    assert len(GOOD) >= 3 and len(BAD) >= 10


def test_schema_is_generated_from_the_script():
    # The script builds the schema from the engine's catalogue (`guideway schema --json`).
    need_binary()
    out = subprocess.run([sys.executable, str(ROOT / "schemas" / "make_job_schema.py"), "--binary", str(BINARY)],
                         capture_output=True, text=True, check=True).stdout
    assert json.loads(out) == json.loads(SCHEMA_PATH.read_text()), \
        "schemas/job.schema.json is stale: rerun schemas/make_job_schema.py"


@pytest.mark.parametrize("path", GOOD, ids=lambda p: Path(p).name)
def test_good_job_matches_schema(path, validator):
    errors = [e.message for e in validator.iter_errors(yaml.safe_load(Path(path).read_text()))]
    assert errors == []


@pytest.mark.parametrize("path", GOOD, ids=lambda p: Path(p).name)
def test_good_job_passes_engine(path):
    need_binary()
    r = validate(path)
    assert r.returncode == 0, r.stderr
    assert re.fullmatch(re.escape(str(path)) + r": ok \(\d+ cases? in \d+ dimensions?\)\n", r.stdout)


@pytest.mark.parametrize("path", BAD, ids=lambda p: Path(p).name)
def test_bad_job_fails_engine_with_its_message(path):
    need_binary()
    expect, _ = header(path)
    r = validate(path)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.splitlines() == [f"{path}:{expect}"]


@pytest.mark.parametrize("path", BAD, ids=lambda p: Path(p).name)
def test_schema_rejects_what_a_schema_can(path, validator):
    _, verdict = header(path)
    if verdict == "unparsable":
        with pytest.raises(yaml.YAMLError):
            yaml.safe_load(Path(path).read_text())
        return
    errors = list(validator.iter_errors(yaml.safe_load(Path(path).read_text())))
    if verdict == "reject":
        assert errors, "the schema should reject this file"
    else:
        assert errors == [], "engine-only problem; the schema accepts the file"


def test_unreadable_file_is_exit_3(tmp_path):
    need_binary()
    r = validate(tmp_path / "missing.yaml")
    assert r.returncode == 3
    assert "cannot read job file" in r.stderr


def test_plan_json_lists_every_case():
    need_binary()
    path = JOBS / "good-dimensional.yaml"
    r = subprocess.run([str(BINARY), "plan", str(path), "--json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    plan = json.loads(r.stdout)
    assert plan["case_count"] == 9 and plan["shape"] == [3, 3]
    assert [d["name"] for d in plan["dimensions"]] == ["zip1", "xi_v"]
    span = plan["dimensions"][0]["members"][0]
    assert span["name"] == "span_length" and span["units"] == "m"
    assert span["values"] == pytest.approx([15.24, 30.48, 45.72], rel=1e-15)  # 50, 100, 150 ft
    ids = [c["id"] for c in plan["cases"]]
    assert len(set(ids)) == 9 and all(re.fullmatch(r"[0-9a-f]{16}", i) for i in ids)
    # completed parameters: section defaults from height (5e6 psi = 3.447e10 Pa)
    assert plan["cases"][0]["params"]["E"] == pytest.approx(3.4473786465841e10, rel=1e-12)


def catalogue():
    need_binary()
    out = subprocess.run([str(BINARY), "schema", "--json"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)["catalogue"]


def test_docs_parameter_table_matches_the_catalogue():
    """docs/job-files.md "Parameters": every catalogue key has a row, and its default column shows
    the catalogue's default (the catalogue is the one source, issue 10 item 1a)."""
    rows = {}
    for line in (ROOT / "docs" / "job-files.md").read_text().replace("\\|", "/").splitlines():
        m = re.match(r"\| (`[^|]+`) \| [RD ]+ \|[^|]*\|[^|]*\|([^|]*)\|", line)
        if m:
            for key in re.findall(r"`([A-Za-z_]+)`", m.group(1)):
                rows[key] = m.group(2).replace("³", "^3").replace("`", "").strip()
    for p in catalogue()["parameters"]:
        assert p["name"] in rows, f"docs/job-files.md has no row for {p['name']}"
        if p["default_text"]:
            assert p["default_text"] in rows[p["name"]], (p["name"], p["default_text"], rows[p["name"]])


def test_schema_refuses_bare_dimensional_numbers_unless_units_si(validator):
    """Usability issue 11, item 1, in the schema: a bare number for a dimensional key is refused,
    with units it is accepted, and units: si accepts it bare; zero needs no unit."""
    base = {"guideway": 1, "name": "t", "study": "design",
            "fixed": {"weight": 60000, "speed": "150 mph", "span_length": "100 ft", "fv": "2 Hz"}}
    def ok(doc):
        return not list(validator.iter_errors(doc))
    assert not ok(base)
    assert ok(dict(base, fixed=dict(base["fixed"], weight="60000 lb")))
    assert ok(dict(base, units="si"))
    assert ok(dict(base, fixed=dict(base["fixed"], weight="60000 lb", pad_length=0)))
    assert not ok(dict(base, fixed=dict(base["fixed"], weight="60000 lb", pad_length="3")))
    sweep = {"guideway": 1, "name": "t", "fixed": {"Vc": 1},
             "sweep": [{"grid": {"span_length": {"from": 10, "to": "30 m", "step": "10 m"}}}]}
    assert not ok(sweep)
    assert ok(dict(sweep, units="si"))
    # Structured values: section family dimensions are the family's own, lengths with units.
    sec = lambda s: dict(base, fixed=dict(base["fixed"], weight="60000 lb", section=s))
    assert ok(sec({"family": "box", "width": "3 m", "web_thickness": "10 in"}))
    assert not ok(sec({"family": "box", "web": "10 in"}))
    assert not ok(sec({"family": "twin_i_beam", "width": "3 m"}))
    assert not ok(sec({"family": "box", "width": 3}))
    assert not ok(sec({"table": [["1 m", "0.1 m^4", "1 m^2"], ["2 m", 0.2, "1 m^2"]]}))
    assert not ok(dict(base, fixed=dict(base["fixed"], weight="60000 lb",
                                        comfort={"table": [[1, "0.04 g"], ["2 Hz", "0.04 g"]]})))
    assert not ok(dict(base, fixed=dict(base["fixed"], weight="60000 lb", check_speeds=["90 mph", 100])))
    assert not ok(dict(base, units="imperial"))
