"""The Python module against the CLI (issue 14, "Must show"; docs/python.md).

* `guideway.case` equals `guideway case --json` bit for bit (outputs, completed parameters, solver,
  histories) on the reference cases of each study: response partial (the report's Fig. 3 point
  k = 3, Vc = 0.66 of `guideway case --help`, and the dimensional guideway of README), response
  coupled, response auto, and design (the `case --help` design example);
* `guideway.cases` equals `guideway.case` case by case, in the order given, for any `jobs`;
* bad input raises `guideway.JobError` (a ValueError) naming the key, with the CLI's message
  (main.cpp prints "error: " + the same text);
* the GIL is released while the engine computes.
"""
import json
import math
import struct
import subprocess
import threading
import time

import numpy as np
import pytest

from engine_binary import guideway_binary
from guideway_module import load


@pytest.fixture(scope="module")
def gw():
    return load()


DIMENSIONAL = {
    "k": 3, "span_length": "100 ft", "speed": "150 mph", "EI": "9.5e12 lb*in^2",
    "mass_per_length": "2.6 slug/ft", "fv": "2 Hz", "weight": "80000 lb",
}
# (name, keyword arguments of guideway.case); the CLI gets the same as KEY=VALUE text.
REFERENCE_CASES = [
    ("partial-fig3", {"k": 3, "Vc": 0.66, "La": 0.5, "Lp": 0.3, "Omega": 1.667}),
    ("partial-dimensional", DIMENSIONAL),
    ("partial-camber-mu", {"k": 2, "Vc": 1.2, "La": 0.4, "Lp": 0.2, "Mu": 0.25, "camber": 0.3}),
    ("coupled", {"solver": "coupled", "k": 3, "Vc": 1.0, "La": 0.5, "Lp": 0.3, "M": 0.1,
                 "Omega": 1.667}),
    ("coupled-dimensional", dict(DIMENSIONAL, solver="coupled", pad_length="30 ft",
                                 attachment_length="50 ft")),
    ("auto", {"solver": "auto", "k": 3, "Vc": 0.66, "La": 0.5, "Lp": 0.3, "M": 0.1, "Omega": 1.667}),
    ("design", {"study": "design", "weight": "80000 lb", "speed": "150 mph",
                "span_length": "100 ft", "k": 3, "pad_length": "30 ft",
                "attachment_length": "50 ft", "fv": "2 Hz"}),
]


def cli_args(params):
    return [f"{k}={v}" for k, v in params.items()]


def cli_json(params, *extra):
    r = subprocess.run([guideway_binary(), "case", *cli_args(params), "--json", *extra],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def bits(x):
    return struct.pack("<d", x)


def assert_bitwise(name, ours, theirs):
    """`theirs` from JSON: the shortest text that reads back to the same double (json_out.h),
    null for NaN/inf. Every finite value must be the same double (same 8 bytes)."""
    ours = np.atleast_1d(np.asarray(ours, dtype=float))
    theirs = [math.nan if v is None else v for v in np.atleast_1d(theirs).tolist()]
    assert len(ours) == len(theirs), name
    for i, (a, b) in enumerate(zip(ours.tolist(), theirs)):
        if math.isnan(b):
            assert not math.isfinite(a), f"{name}[{i}]: {a} where the CLI prints null"
        else:
            assert bits(a) == bits(b), f"{name}[{i}]: {a!r} != {b!r}"


@pytest.mark.parametrize("name,params", REFERENCE_CASES, ids=[n for n, _ in REFERENCE_CASES])
def test_case_equals_cli_json_bit_for_bit(gw, name, params):
    expected = cli_json(params)
    assert expected["status"] == "done", expected["error"]
    out = gw.case(params=True, **params)
    assert list(out) == list(expected["outputs"]), "same outputs, in the catalogue's order"
    for key, value in expected["outputs"].items():
        assert_bitwise(key, out[key], value)
        # NumPy arrays exactly for the catalogue's vector outputs, floats for the scalars
        vector = next(o["trailing"] for o in gw.outputs(expected["study"]) if o["name"] == key)
        assert isinstance(out[key], np.ndarray if vector else float), key
    assert out.solver == expected["solver"]
    assert out.study == expected["study"]
    assert sorted(out.params) == sorted(expected["params"])
    for key, value in expected["params"].items():
        if isinstance(value, str):
            assert out.params[key] == value, key
        else:
            assert_bitwise(key, out.params[key], value)


def test_histories_equal_cli_bit_for_bit(gw):
    params = {"k": 3, "Vc": 0.66, "La": 0.5, "Lp": 0.3}
    expected = cli_json(params, "--histories")
    out = gw.case(histories=True, **params)
    assert sorted(out.histories) == sorted(expected["histories"])
    for key, value in expected["histories"].items():
        assert_bitwise(key, out.histories[key], value)


def test_outputs_come_from_the_engine_catalogue(gw):
    """The keys of a case are the catalogue's (guideway.outputs), not a list in Python: every
    output the CLI prints for the case is in the catalogue and in the same order."""
    for study, params in (("response", REFERENCE_CASES[0][1]), ("design", REFERENCE_CASES[-1][1])):
        names = [o["name"] for o in gw.outputs(study)]
        out = gw.case(**params)
        assert [n for n in names if n in out] == list(out)
        for o in gw.outputs(study):
            assert o["units"] and o["long_name"], o


def test_outputs_behave_as_the_dict_of_their_values(gw):
    """Outputs convert each value from the engine's result when it is first read (docs/python.md);
    what a user sees is a dict of those values (the contract of the result: names in catalogue
    order, the same values bit for bit, the same object on every read), with its attributes."""
    import pickle

    a = gw.case(**REFERENCE_CASES[0][1])
    plain = dict(gw.case(**REFERENCE_CASES[0][1]))  # another case object, every value converted
    assert type(plain) is dict and list(a) == list(plain) and len(a) == len(plain)
    first = a["rms_front"]
    assert a["rms_front"] is first and "Ym" in a and "nonsense" not in a and 3 not in a
    assert a.get("nonsense") is None
    with pytest.raises(KeyError):
        a["nonsense"]
    assert list(a.keys()) == list(plain.keys())
    for (key, value), (key2, value2), value3 in zip(a.items(), plain.items(), a.values()):
        assert key == key2 and value3 is value
        assert np.asarray(value).tobytes() == np.asarray(value2).tobytes(), key
    assert a["rms_front"] is first  # still the object read first, now that all are converted
    assert a == dict(a) == {**a} == a.copy() and type(a.copy()) is dict and a != {}
    assert repr(a) == repr(dict(a)) and (a | {"x": 1.0})["x"] == 1.0
    back = pickle.loads(pickle.dumps(a))
    assert isinstance(back, gw.Outputs) and list(back) == list(a)
    assert (back.study, back.solver, back.histories, back.params) == (a.study, a.solver, None, None)
    assert all(np.asarray(back[k]).tobytes() == np.asarray(a[k]).tobytes() for k in a)
    a["note"] = 1.0  # assignable, as the dict was; a new key goes last
    assert list(a)[-1] == "note" and a.pop("note") == 1.0 and list(a) == list(plain)
    # results of cases() outlive the call and each other (each keeps its own engine result)
    many = gw.cases([REFERENCE_CASES[0][1], REFERENCE_CASES[-1][1]], jobs=2)
    last = many.pop()
    assert last.study == "design" and np.asarray(many[0]["Ym"]).tobytes() == np.asarray(a["Ym"]).tobytes()
    assert list(last) == list(gw.case(**REFERENCE_CASES[-1][1]))


# ----------------------------------------------------------------------------- bad input

BAD_INPUTS = [
    ({"k": 3, "Vc": 0.66, "span_length": 100}, "span_length"),  # bare number, dimensional key
    ({"k": 3, "Vc": 0.66, "nonsense": 1}, "nonsense"),  # unknown key
    ({"k": 3, "Vc": -1}, "Vc"),  # out of range
    ({"k": 0.5, "Vc": 0.66}, "k"),  # not an integer
    ({"study": "shopping", "k": 3}, "study"),
    ({"solver": "magic", "k": 3}, "solver"),
    ({"k": 3, "Vc": 0.66, "speed": "150 mph"}, None),  # conflicting keys
    ({"k": 3, "speed": "150 parsecs"}, "speed"),  # unknown unit
    ({"study": "design", "speed": "150 mph"}, None),  # required keys missing
]


@pytest.mark.parametrize("params,key", BAD_INPUTS, ids=[str(i) for i in range(len(BAD_INPUTS))])
def test_bad_input_raises_job_error_with_the_cli_message(gw, params, key):
    r = subprocess.run([guideway_binary(), "case", *cli_args(params), "--json"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r.stderr  # usage error (errors.h)
    cli_message = r.stderr.strip()
    assert cli_message.startswith("error: ")
    with pytest.raises(gw.JobError) as info:
        gw.case(**params)
    assert isinstance(info.value, ValueError)
    assert "error: " + str(info.value) == cli_message
    if key is not None:
        assert info.value.key == key
    assert info.value.key is not None and str(info.value).startswith(info.value.key + ": ")


def test_bare_numbers_with_units_si_as_the_cli(gw):
    params = {"k": 3, "span_length": 30.48, "speed": 67.056, "EI": 2.72e10,
              "mass_per_length": 125.0, "fv": 2, "weight": 355858.0}
    expected = cli_json(params, "--units", "si")
    out = gw.case(units="si", **params)
    for key, value in expected["outputs"].items():
        assert_bitwise(key, out[key], value)


def test_cases_bad_input_names_the_case_and_key(gw):
    good = {"k": 3, "Vc": 0.66}
    with pytest.raises(gw.JobError) as info:
        gw.cases([good, good, {"k": 3, "Vc": 0.66, "span_length": 100}, good])
    assert info.value.index == 2 and info.value.key == "span_length"
    single = pytest.raises(gw.JobError, gw.case, k=3, Vc=0.66, span_length=100)
    assert str(info.value) == "case 2: " + str(single.value)


def test_a_failed_case_raises_case_error_with_the_cli_message(gw):
    """A case that runs and fails (the CLI's exit 1, its message in --json's "error")."""
    # A design the section family cannot reach (the family ends at 1 ft); a coupled case without
    # Omega is refused before it runs now (a JobError, engine/src/input/case_rules.cpp).
    params = {"study": "design", "weight": "80000 lb", "speed": "150 mph", "span_length": "100 ft",
              "fv": "2 Hz", "section": "{family: twin_i_beam, max_height: 1 ft}"}
    r = subprocess.run([guideway_binary(), "case", *cli_args(params), "--json"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    expected = json.loads(r.stdout)
    assert expected["status"] == "failed"
    with pytest.raises(gw.CaseError) as info:
        gw.case(**params)
    assert str(info.value) == expected["error"]
    ok = {"k": 3, "Vc": 0.66}
    with pytest.raises(gw.CaseError) as info:
        gw.cases([ok, params, ok])
    assert info.value.index == 1 and str(info.value) == "case 1: " + expected["error"]
    mixed = gw.cases([ok, params, ok], errors="return")
    assert isinstance(mixed[1], gw.CaseError) and mixed[1].index == 1
    assert mixed[0]["Ym"] == mixed[2]["Ym"] == gw.case(**ok)["Ym"]


# ----------------------------------------------------------------------------- many cases


def test_cases_equal_case_in_order_for_any_jobs(gw):
    dicts = [{"k": k, "Vc": vc, "La": 0.5, "Lp": 0.3} for k in (1, 2, 3) for vc in np.linspace(0.2, 2.0, 7)]
    dicts.append(dict(REFERENCE_CASES[-1][1]))  # a design case among them
    dicts.append({"solver": "coupled", "k": 2, "Vc": 0.8, "M": 0.05, "Omega": 1.667})
    singles = [gw.case(**d) for d in dicts]
    for jobs in (1, 2, 3):
        many = gw.cases(dicts, jobs=jobs)
        assert len(many) == len(singles)
        for i, (a, b) in enumerate(zip(many, singles)):
            assert list(a) == list(b), i
            for key in a:
                assert np.asarray(a[key]).tobytes() == np.asarray(b[key]).tobytes(), (i, key)
            assert a.solver == b.solver and a.study == b.study


def test_jobs_outside_the_cli_range_is_the_cli_message(gw):
    r = subprocess.run([guideway_binary(), "run", "nonexistent.yaml", "-j", "0"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    with pytest.raises(gw.JobError) as info:
        gw.cases([{"k": 3, "Vc": 0.66}], jobs=0)
    assert "error: " + str(info.value) == r.stderr.strip()


def test_the_gil_is_released_while_cases_compute(gw):
    """While another thread computes 3000 cases on one worker (the engine in C++), this thread
    keeps running Python. With the GIL held through the call it could not run until the call
    returned: its longest pause would be the whole computation."""
    dicts = [{"k": 3, "Vc": 0.1 + 1e-3 * i, "La": 0.5, "Lp": 0.3} for i in range(3000)]
    t = threading.Thread(target=gw.cases, args=(dicts,), kwargs={"jobs": 1})
    stamps = []
    t.start()
    while t.is_alive():
        stamps.append(time.monotonic())
        time.sleep(0.001)
    t.join()
    elapsed = stamps[-1] - stamps[0]
    longest = max(b - a for a, b in zip(stamps, stamps[1:]))
    assert elapsed > 0.1, elapsed  # the engine ran long enough to tell
    assert len(stamps) >= 10 and longest < 0.5 * elapsed, (len(stamps), longest, elapsed)
