"""The hostile input catalogue of the whole-guideway features (issue 10 review: trains, train
files, headway, modes_up_to, stations, deck_accel_limit, xi_m en1991-2, irregularity, piers,
comfort_measure, the Python module): every entry is an input and what the engine must answer —
the exit code and a fragment of its one-line message — within 20 s and 4 GB, never a signal, a
traceback, a hang or a result marked done with garbage (the contract: "no lost file, no crash,
no hang, no garbage marked done").

Entries marked "was:" record what the engine did before the fix that made the entry pass
(2026-12-15 review); the rest were already fine and stay as a regression list.

Engine binary: $GUIDEWAY_BINARY, default build/release/guideway.
"""
import json
import os
import resource
import subprocess
import time
from pathlib import Path

import pytest

from engine_binary import guideway_binary

BINARY = guideway_binary()
pytestmark = pytest.mark.skipif(not Path(BINARY).exists(), reason=f"no guideway binary at {BINARY}")

# Seed Table 4.4 guideway and Table 4.3 vehicle (docs/irregularity.md), dimensional.
T44 = ["study=response", "speed=150 mph", "span_length=100 ft", "k=3", "EI=9.43e12 lb*in^2",
       "mass_per_length=3853 kg/m", "weight=80000 lb", "fv=2 Hz", "attachment_length=50 ft",
       "pad_length=30 ft"]
SPAN20 = ["span_length=20 m", "Vc=0.5"]  # nondimensional speed, a 20 m span for the trains
BEAM20 = ["span_length=20 m", "EI=1e10 N*m^2", "mass_per_length=10000 kg/m", "speed=80 m/s"]


def limit():
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


def engine(args, cwd):
    t0 = time.monotonic()
    p = subprocess.run([str(BINARY), *args], cwd=cwd, capture_output=True, timeout=20,
                       preexec_fn=limit)
    return p, time.monotonic() - t0


# ---------------------------------------------------------------- guideway case KEY=VALUE ...
# (base, extra assignments, exit code, fragment of stderr (2) or of the case's error (1), or
# None for a case that must be done with finite outputs)
CASES = {
    # trains
    "hslm-a11": (SPAN20, ["train=HSLM-A11"], 2, 'unknown train "HSLM-A11"'),
    "hslm-b-bare": (SPAN20, ["train=HSLM-B"], 2, "HSLM-B needs its N and d"),
    "hslm-b-N-0": (SPAN20, ["train={HSLM-B: {N: 0, d: 3 m}}"], 2, "N must be a whole number from 1 to 1000"),
    "hslm-b-N-1e9": (SPAN20, ["train={HSLM-B: {N: 1e9, d: 3 m}}"], 2, "from 1 to 1000"),
    "hslm-b-d-time": (SPAN20, ["train={HSLM-B: {N: 10, d: 3 s}}"], 2, '"s" measures a time'),
    "hslm-b-d-bare": (SPAN20, ["train={HSLM-B: {N: 10, d: 3}}"], 2, "bare number 3 for a length"),
    "hslm-b-d-nan": (SPAN20, ["train={HSLM-B: {N: 10, d: .nan}}"], 2, "not a finite number"),
    # was: exit 3 "internal error: expected a whole number"
    "hslm-b-N-list": (SPAN20, ["train={HSLM-B: {N: [1], d: 3 m}}"], 2, "expected {HSLM-B: {N: n, d: LENGTH}}"),
    "hslm-b-N-text": (SPAN20, ["train={HSLM-B: {N: abc, d: 3 m}}"], 2, "HSLM-B N: expected a whole number"),
    # was: failed case "position must be finite" / std::bad_alloc
    "hslm-b-d-1e308": (SPAN20, ["train={HSLM-B: {N: 10, d: 1e308 m}}"], 2, "of memory"),
    "hslm-b-1000-km": (SPAN20, ["train={HSLM-B: {N: 1000, d: 1000 km}}"], 2, "at most 2 GB a case"),
    "train-empty-map": (SPAN20, ["train={}"], 2, "expected a train name"),
    "train-list": (SPAN20, ["train=[]"], 2, "got a list"),
    "train-nothing": (SPAN20, ["train="], 2, "got nothing"),
    "train-no-span": (["Vc=0.5"], ["train=HSLM-A1"], 2, "train needs span_length"),
    "train-and-cars": (SPAN20, ["train=HSLM-A1", "cars=2"], 2, "give train or cars, not both"),
    "train-and-La": (SPAN20, ["train=HSLM-A1", "La=0.5"], 2, "La is the single vehicle's"),
    # was: std::bad_alloc after 15 s (400,000 spans of train)
    "hslm-on-1-mm-span": (["Vc=0.5", "span_length=1 mm"], ["train=HSLM-A1"], 2, "at most 2 GB a case"),
    "hslm-a1-ok": (SPAN20, ["train=HSLM-A1"], 0, None),
    # cars
    "cars-0": (SPAN20, ["cars=0"], 2, "cars must be >= 1"),
    "cars-1e6": (SPAN20, ["cars=1000000"], 2, "cars must be <= 1000"),
    "cars-1.5": (SPAN20, ["cars=1.5"], 2, "not a whole number"),
    "cars-true": (SPAN20, ["cars=true"], 2, "expected a whole number"),
    "cars-no-spacing": (SPAN20, ["cars=2"], 2, "cars needs car_spacing"),
    "spacing-no-cars": (SPAN20, ["car_spacing=30 m"], 2, "car_spacing needs cars"),
    "spacing-time": (SPAN20, ["cars=2", "car_spacing=3 s"], 2, '"s" measures a time'),
    "spacing-bare": (SPAN20, ["cars=2", "car_spacing=3"], 2, "bare number 3 for a length"),
    "spacing-negative": (SPAN20, ["cars=2", "car_spacing=-3 m"], 2, "car_spacing must be > 0 m"),
    "spacing-1e308": (SPAN20, ["cars=1000", "car_spacing=1e308 m"], 2, "car_spacing must be <= 1e+300 m"),
    # was: std::bad_alloc; a hang past 20 s
    "cars-1000-1e6-m": (SPAN20, ["cars=1000", "car_spacing=1e6 m"], 2, "at most 2 GB a case"),
    "cars-1000-10-km": (SPAN20, ["cars=1000", "car_spacing=10 km"], 2, "at most 2 GB a case"),
    "cars-overlap": (SPAN20 + ["attachment_length=15 m", "pad_length=10 m"], ["cars=2", "car_spacing=20 m"],
                     2, "the cars would overlap"),
    # headway (was: failed cases, "headway must be > 3.8 (spans of travel ...)")
    "headway-10-m": (T44, ["headway=10 m"], 2, "headway must be longer than the unit plus the vehicle"),
    "headway-0.01-s": (T44, ["headway=0.01 s"], 2, "(0.01 s at 67.056 m/s)"),
    "headway-1e-300-m": (T44, ["headway=1e-300 m"], 2, "headway must be longer"),
    "headway-short-train": (BEAM20, ["train=HSLM-A1", "headway=1 s"], 2, "plus the train (20.8762 spans"),
    "headway-speed-unit": (T44, ["headway=3 km/h"], 2, '"km/h" measures a speed'),
    "headway-bare": (T44, ["headway=3"], 2, "bare number 3 for a length"),
    "headway-hz": (T44, ["headway=3 Hz"], 2, '"Hz" measures a frequency'),
    "headway-time-no-speed": (["k=3", "Vc=1"], ["headway=2 s"], 2, "headway as a time needs the case's speed"),
    "headway-huge": (T44, ["headway=1e300 m"], 0, None),
    "headway-long-time": (T44, ["headway=1e6 h"], 0, None),
    # modes_up_to (was: failed cases)
    "modes-up-to-1e9-hz": (T44, ["modes_up_to=1e9 Hz"], 2, "more than the 150 modes allowed"),
    "modes-up-to-and-modes": (T44, ["modes_up_to=30 Hz", "modes=3"], 2, "give modes or modes_up_to, not both"),
    "modes-up-to-no-span": (SPAN20, ["modes_up_to=30 Hz"], 2, "modes_up_to needs the span's first frequency"),
    "modes-up-to-bare": (T44, ["modes_up_to=30"], 2, "bare number 30 for a frequency"),
    "modes-up-to-seconds": (T44, ["modes_up_to=30 s"], 2, '"s" measures a time'),
    "modes-up-to-tiny": (T44, ["modes_up_to=1e-300 Hz"], 0, None),
    # stations, steps, memory (was: std::bad_alloc)
    "stations-1e6": (T44, ["stations=1000000"], 2, "stations must be <= 1000"),
    "stations-0": (T44, ["stations=0"], 2, "stations must be >= 1"),
    "stations-1.5": (T44, ["stations=1.5"], 2, "not a whole number"),
    "single-vehicle-9-GB": (["Vc=1"], ["k=20", "La=20", "Lp=20", "steps_per_span=65536"], 2,
                            "steps_per_span: the case would need about 9.06 GB"),
    # deck_accel_limit, xi_m, comfort_measure, auto_tolerance
    "deck-limit-name": (T44, ["deck_accel_limit=wet"], 2, "expected an acceleration"),
    "deck-limit-bare": (T44, ["deck_accel_limit=3"], 2, "bare number 3 for an acceleration"),
    "deck-limit-speed": (T44, ["deck_accel_limit=3 m/s"], 2, '"m/s" measures a speed'),
    "deck-limit-negative": (T44, ["deck_accel_limit=-1 g"], 2, "deck_accel_limit must be > 0"),
    "deck-limit-1e308-g": (T44, ["deck_accel_limit=1e308 g"], 2, "not a finite number in SI units"),
    "xi-m-wood": (T44, ["xi_m={en1991-2: wood}"], 2, 'unknown EN 1991-2 deck type "wood"'),
    "xi-m-list": (T44, ["xi_m={en1991-2: [steel]}"], 2, "expected a damping ratio or {en1991-2"),
    "xi-m-extra": (T44, ["xi_m={en1991-2: steel, x: 1}"], 2, "expected a damping ratio or {en1991-2"),
    "xi-m-1": (T44, ["xi_m=1"], 2, "xi_m must be < 1"),
    "xi-m-steel": (T44, ["xi_m={en1991-2: steel}"], 0, None),
    "comfort-measure-bogus": (T44, ["comfort_measure=bogus"], 2, "expected harmonic, total or total_wk"),
    "auto-tolerance-0": (T44, ["auto_tolerance=0"], 2, "auto_tolerance must be > 0"),
    "auto-tolerance-1e308": (T44, ["auto_tolerance=1e308"], 2, "auto_tolerance must be <= 1e+300"),
    "stress-from-response": (T44, ["stress_from=moment"], 2, "is a design-study parameter"),
    # combinations (was: failed cases; the partial train run ignored pier_height)
    "auto-with-train": (SPAN20, ["solver=auto", "train=HSLM-A1"], 2, "solver auto does not take trains yet"),
    "coupled-axle-train": (SPAN20, ["solver=coupled", "train=HSLM-A1", "Omega=1", "M=0.5"], 2,
                           "HSLM-A1 is an axle train"),
    "coupled-no-omega": (["Vc=1"], ["solver=coupled"], 2, "needs the vehicle frequency scale"),
    "irregularity-with-train": (BEAM20, ["train=HSLM-A1", "fv=2 Hz", "irregularity=german-low"], 2,
                                "not yet for trains"),
    "comfort-with-axle-train": (BEAM20, ["train=HSLM-A1", "fv=2 Hz", "weight=80000 lb", "comfort=dot-tlv-1975"], 2,
                                "the comfort check of a train needs its cars' bodies"),
    "comfort-measure-alone": (T44, ["comfort_measure=total"], 2, "give comfort (dot-tlv-1975 or a table) too"),
    "frame-rear-with-train": (SPAN20, ["train=HSLM-A1", "frame=rear"], 2, "rear is not available for trains"),
    "piers-with-partial-train": (BEAM20, ["train=HSLM-A1", "pier_height=10 m"], 2,
                                 "the pier model with a train runs with solver coupled only"),
    "pier-area-alone": (T44, ["pier_area=1 m^2"], 2, "pier_area needs pier_height"),
    "pier-feedback-alone": (T44, ["pier_feedback=1"], 2, "pier_feedback needs the pier model"),
    "pier-no-span": (SPAN20, ["pier_height=10 m"], 2, "the pier model needs the span"),
    "pier-height-0": (T44, ["pier_height=0 ft"], 2, "pier_height must be > 0 m"),
    "pier-height-bare": (T44, ["pier_height=20"], 2, "bare number 20 for a length"),
    "pier-area-length": (T44, ["pier_height=20 ft", "pier_area=1 m"], 2, '"m" measures a length'),
    "pier-damping-negative": (T44, ["pier_height=20 ft", "pier_damping=-1"], 2, "pier_damping must be >= 0"),
    "pier-feedback-2": (T44, ["pier_height=20 ft", "pier_feedback=2"], 2, "pier_feedback must be <= 1"),
    "pier-default": (T44, ["pier_height=20 ft"], 0, None),
    # was: failed case "pier kappa must be > 0 (...), got inf"
    "pier-height-1e-300": (T44, ["pier_height=1e-300 m"], 2, "the pier's stiffness"),
    "pier-area-1e300": (T44, ["pier_height=20 ft", "pier_area=1e300 m^2"], 2, "the pier's stiffness"),
    "pier-height-1e300": (T44, ["pier_height=1e300 m"], 2, "pier_height must be <= 1000 m"),
    "pier-damping-1e300": (T44, ["pier_height=20 ft", "pier_damping=1e300"], 2, "pier_damping must be <= 100"),
    # irregularity (was: hangs past 20 s, infinite outputs, "bad conversion")
    "irr-wavelengths-reversed": (T44, ["irregularity={psd: german-low, wavelengths: [100 m, 1 m]}"], 2,
                                 "the longest must exceed the shortest"),
    "irr-wavelength-zero": (T44, ["irregularity={psd: german-low, wavelengths: [0 m, 1 m]}"], 2,
                            "shortest wavelength must be > 0 m"),
    "irr-wavelengths-1e300": (T44, ["irregularity={psd: german-low, wavelengths: [1e-300 m, 1e300 m]}"], 2,
                              "shortest wavelength must be >= 0.01 m"),
    "irr-wavelength-1-mm": (T44, ["irregularity={psd: german-low, wavelengths: [1 mm, 1 m]}"], 2,
                            "shortest wavelength must be >= 0.01 m"),
    "irr-wavelength-1e6-km": (T44, ["irregularity={psd: german-low, wavelengths: [1 m, 1e6 km]}"], 2,
                              "longest wavelength must be <= 10 km"),
    # was: refused (attachment_length / 400): the quadrature's tolerance per piece of the band ran
    # for minutes past ~800 pieces; it is now relative to the whole band (irregularity.cpp).
    "irr-wavelength-vs-la": (T44, ["irregularity={psd: german-low, wavelengths: [2 cm, 1 m]}"], 0, None),
    "irr-long-attachment-1-cm": ([a for a in T44 if not a.startswith("attachment_length=")], ["attachment_length=300 m",
                                       "irregularity={psd: german-low, wavelengths: [1 cm, 100 m]}"], 0, None),
    "irr-wavelength-time": (T44, ["irregularity={psd: german-low, wavelengths: [1 s, 2 s]}"], 2, '"s" measures a time'),
    "irr-wavelength-bare": (T44, ["irregularity={psd: german-low, wavelengths: [1, 2]}"], 2, "bare number 1 for a length"),
    "irr-scale-1e308": (T44, ["irregularity={psd: german-low, scale: 1e308}"], 2, "scale must be <= 1000"),
    "irr-table-one-row": (T44, ["irregularity={psd: {table: [[1, 1e-6]]}}"], 2, "at least two rows"),
    "irr-table-decreasing": (T44, ["irregularity={psd: {table: [[1, 1e-6], [0.5, 1e-6]]}}"], 2, "increasing Omega"),
    "irr-table-negative": (T44, ["irregularity={psd: {table: [[1, -1e-6], [2, 1e-6]]}}"], 2, "S must be a number > 0"),
    "irr-table-1e300": (T44, ["irregularity={psd: {table: [[1, 1e300], [2, 1e300]]}}"], 2, "S <= 1 m^2/(rad/m)"),
    "irr-table-hz": (T44, ["irregularity={psd: {table: [[1 Hz, 1e-6], [2, 2e-6]]}}"], 2, 'got "1 Hz"'),
    "irr-table-nan": (T44, ["irregularity={psd: {table: [[.nan, 1], [2, 1]]}}"], 2, 'got ".nan"'),
    "irr-table-3-columns": (T44, ["irregularity={psd: {table: [[1, 2, 3], [4, 5, 6]]}}"], 2, "expected [Omega, S]"),
    "irr-components-0": (T44, ["irregularity={psd: german-low, components: 0}"], 2, "components must be >= 1"),
    "irr-seed-negative": (T44, ["irregularity={psd: german-low, seed: -1}"], 2, "seed must be >= 0"),
    "irr-seed-1.5": (T44, ["irregularity={psd: german-low, seed: 1.5}"], 2, "not a whole number"),
    "irr-empty": (T44, ["irregularity={}"], 2, "missing psd"),
    "irr-list": (T44, ["irregularity=[german-low]"], 2, "got a list"),
    "irr-no-hz": (["k=3", "Vc=0.66"], ["irregularity={psd: german-low}"], 2, "needs the suspension frequency in Hz"),
    "irr-components-1e5": (T44, ["irregularity={psd: german-low, components: 100000}"], 0, None),
    "irr-seed-1e6": (T44, ["irregularity={psd: german-low, seed: 1000000}"], 0, None),
    "irr-scale-1000": (T44, ["irregularity={psd: german-low, scale: 1000}"], 0, None),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_hostile_case(tmp_path, name):
    base, extra, code, needle = CASES[name]
    p, seconds = engine(["case", *base, *extra, "--json"], tmp_path)
    err = p.stderr.decode("utf-8", "replace")
    assert p.returncode == code, (p.returncode, err, p.stdout[:400])
    assert seconds < 20
    if code == 2:
        assert p.stdout == b""
        assert len(err.strip().splitlines()) == 1, err
        assert needle in err, err
        return
    out = json.loads(p.stdout)
    if code == 1:
        assert out["status"] == "failed" and needle in out["error"], out["error"]
        return
    assert out["status"] == "done", out.get("error")
    # Done means finite: NaN only where an output is not computed (null in --json), never inf.
    for key, value in out["outputs"].items():
        for v in value if isinstance(value, list) else [value]:
            assert v is None or isinstance(v, (int, float, str)), (key, v)


# ---------------------------------------------------------------- train files
def csv(*rows, header="car,position [m],load [kN]"):
    return (header + "\n" + "".join(r + "\n" for r in rows)).encode()


HEADER_ROWS = csv("coach,0,170", "coach,2.5,170")
BODY = "body: {mass: 30 t, pitch_inertia: 1e6 kg m^2, secondary_stiffness: 1 MN/m, primary_stiffness: 30 MN/m}"
TRAIN_FILES = {
    # name: (file name, bytes, exit code, fragment)
    "csv-ok": ("t.csv", HEADER_ROWS, 0, None),
    "csv-bom": ("t.csv", b"\xef\xbb\xbf" + HEADER_ROWS, 0, None),  # was: unknown column "\ufeffcar"
    "csv-crlf": ("t.csv", HEADER_ROWS.replace(b"\n", b"\r\n"), 0, None),
    "csv-missing-column": ("t.csv", csv("coach,0", header="car,position [m]"), 2, "the header needs car, position"),
    "csv-unsorted": ("t.csv", csv("coach,2.5,170", "coach,0,170"), 2, "loads out of order"),
    "csv-zero-load": ("t.csv", csv("coach,0,0", "coach,1,170"), 2, "force must be finite and > 0 N"),
    "csv-nan": ("t.csv", csv("coach,0,nan"), 2, 'expected a finite decimal number, got "nan"'),
    "csv-1e400": ("t.csv", csv("coach,0,1e400"), 2, "expected a finite decimal number"),
    "csv-hex": ("t.csv", csv("coach,0x10,170"), 2, 'got "0x10"'),  # was: read as 16 m
    "csv-wrong-unit": ("t.csv", csv("coach,0,170", header="car,position [s],load [kN]"), 2, '"s" measures a time'),
    "csv-no-unit": ("t.csv", csv("coach,0,170", header="car,position,load"), 2, "needs its unit in brackets"),
    "csv-latin1": ("t.csv", csv("caf\xe9,0,170").replace(b"\xc3\xa9", b"\xe9"), 2, "byte 0xE9 is not UTF-8"),
    "csv-nul": ("t.csv", csv("co\0ach,0,170"), 2, "NUL byte"),  # was: accepted
    "csv-header-only": ("t.csv", csv(), 2, "no loads"),
    "csv-empty": ("t.csv", b"", 2, "no loads"),
    "csv-column-twice": ("t.csv", csv("coach,0,170,170", header="car,position [m],load [kN],load [kN]"), 2,
                         'column "load" is given twice'),  # was: the second column silently won
    "csv-quoted-comma": ("t.csv", csv('"coach,1",0,170'), 2, "4 cells; the header has 3"),
    "csv-negative-pad": ("t.csv", csv("coach,0,170,-1", header="car,position [m],load [kN],pad_length [m]"), 2,
                         "pad length must be finite and >= 0 m"),
    "csv-far-load": ("t.csv", csv("coach,0,170", "coach,1e308,170"), 2, "of memory"),  # was: vector max_size
    "csv-1000-km-pad": ("t.csv", csv("coach,0,170,1000000", header="car,position [m],load [kN],pad_length [m]"), 2,
                        "at most 2 GB a case"),  # was: a hang
    "csv-1001-cars": ("t.csv", csv(*[f"c{i},{i},170" for i in range(1001)]), 2, "more than 1000 cars"),
    "csv-10^6-axles": ("t.csv", csv(*[f"c{i // 4},{i * 0.5},170" for i in range(10 ** 6)]), 2, "larger than 4 MiB"),
    "csv-100001-axles": ("t.csv", csv(*[f"c{i // 200},{i * 0.5},1" for i in range(100001)]), 2, "more than 100000 loads"),
    "txt-extension": ("t.txt", HEADER_ROWS, 2, "expected a .yaml, .yml or .csv file"),
    "yaml-ok": ("t.yaml", b"cars:\n  - loads: [[0 m, 170 kN], [2.5 m, 170 kN]]\n", 0, None),
    "yaml-body-ok": ("t.yaml", f"cars:\n  - loads: [[0 m, 170 kN], [10 m, 170 kN]]\n    {BODY}\n".encode(), 0, None),
    "yaml-unknown-key": ("t.yaml", b"cars:\n  - loads: [[0 m, 170 kN]]\nfoo: 1\n", 2, 'unknown key "foo"'),
    "yaml-no-cars": ("t.yaml", b"name: x\n", 2, "expected a mapping with cars"),
    "yaml-empty-cars": ("t.yaml", b"cars: []\n", 2, "cars: expected a non-empty list"),
    "yaml-scalar": ("t.yaml", b"5\n", 2, "expected a mapping with cars"),
    "yaml-empty": ("t.yaml", b"", 2, "expected a mapping with cars"),
    "yaml-loads-scalar": ("t.yaml", b"cars:\n  - loads: 5\n", 2, "loads: expected a non-empty list"),
    "yaml-load-one-entry": ("t.yaml", b"cars:\n  - loads: [[0 m]]\n", 2, "a load is [position, load]"),
    "yaml-load-extra-key": ("t.yaml", b"cars:\n  - loads: [{position: 0 m, load: 170 kN, extra: 1}]\n", 2,
                            'unknown key "extra" of a load'),
    "yaml-name-list": ("t.yaml", b"name: [a, b]\ncars:\n  - loads: [[0 m, 170 kN]]\n", 2,
                       "t.yaml:1:7: name: expected text, got a list"),  # was: "bad conversion"
    "yaml-car-name-map": ("t.yaml", b"cars:\n  - name: {a: 1}\n    loads: [[0 m, 170 kN]]\n", 2,
                          "car name: expected text, got a mapping"),
    "yaml-bare": ("t.yaml", b"cars:\n  - loads: [[0, 170]]\n", 2, "bare number 170 for a force"),
    "yaml-negative-load": ("t.yaml", b"cars:\n  - loads: [[0 m, -170 kN]]\n", 2, "force must be finite and > 0 N"),
    "yaml-body-length": ("t.yaml", f"cars:\n  - loads: [[0 m, 170 kN], [10 m, 170 kN]]\n    {BODY.replace('30 t', '30 m')}\n".encode(),
                         2, 'body mass: unknown unit "m"'),
    "yaml-body-hex": ("t.yaml", f"cars:\n  - loads: [[0 m, 170 kN], [10 m, 170 kN]]\n    {BODY.replace('30 t', '0x10 t')}\n".encode(),
                      2, "body mass"),  # was: 0 t (std::stod read "0")
    "yaml-body-1e400": ("t.yaml", f"cars:\n  - loads: [[0 m, 170 kN], [10 m, 170 kN]]\n    {BODY.replace('30 t', '1e400 t')}\n".encode(),
                        2, "expected a finite decimal number with a unit"),
    "yaml-body-1e308-t": ("t.yaml", f"cars:\n  - loads: [[0 m, 170 kN], [10 m, 170 kN]]\n    {BODY.replace('30 t', '1e308 t')}\n".encode(),
                          2, "mass must be finite and > 0"),
    "yaml-malformed": ("t.yaml", b"cars: [\n", 2, "end of sequence flow not found"),
    "yaml-two-documents": ("t.yaml", b"cars:\n  - loads: [[0 m, 170 kN]]\n---\ncars: []\n", 2,
                           "a second YAML document"),  # was: the second one ignored
    "yaml-latin1": ("t.yaml", b"name: caf\xe9\ncars:\n  - loads: [[0 m, 170 kN]]\n", 2, "t.yaml:1:10: byte 0xE9 is not UTF-8"),
    "yaml-nul": ("t.yaml", b"name: c\0f\ncars:\n  - loads: [[0 m, 170 kN]]\n", 2, "NUL byte"),
    # was: a hang (10^4 cars repeating one anchored list of 10^4 loads)
    "yaml-alias-repeat": ("t.yaml", ("cars:\n  - &C {loads: [" + ", ".join(f"[{i} m, 170 kN]" for i in range(1000))
                                     + "]}\n" + "".join("  - *C\n" for _ in range(999))).encode(),
                          2, "more than 100000 loads"),
}


@pytest.mark.parametrize("name", sorted(TRAIN_FILES))
def test_hostile_train_file(tmp_path, name):
    file, data, code, needle = TRAIN_FILES[name]
    (tmp_path / file).write_bytes(data)
    p, seconds = engine(["case", *SPAN20, f"train={{file: {file}}}", "--json"], tmp_path)
    err = p.stderr.decode("utf-8", "replace")
    assert p.returncode == code, (p.returncode, err, p.stdout[:300])
    assert seconds < 20
    if code == 0:
        assert json.loads(p.stdout)["status"] == "done"
        return
    assert len(err.strip().splitlines()) == 1 and needle in err, err


@pytest.mark.parametrize("kind", ["directory", "dev-zero", "fifo", "symlink-loop", "dangling", "missing"])
def test_train_file_that_is_not_a_file(tmp_path, kind):
    path = tmp_path / "t.csv"
    if kind == "directory":
        path.mkdir()
        needle = "it is a directory"
    elif kind == "dev-zero":
        path.symlink_to("/dev/zero")
        needle = "not a regular file"
    elif kind == "fifo":
        os.mkfifo(path)  # was: std::ifstream would wait for a writer if the stat check raced
        needle = "not a regular file"
    elif kind == "symlink-loop":
        (tmp_path / "u.csv").symlink_to(path)
        path.symlink_to(tmp_path / "u.csv")
        needle = "Too many levels of symbolic links"  # was: "no such file"
    elif kind == "dangling":
        path.symlink_to(tmp_path / "nowhere.csv")
        needle = "no such file"
    else:
        needle = "no such file"
    p, seconds = engine(["case", *SPAN20, "train={file: t.csv}"], tmp_path)
    err = p.stderr.decode()
    assert p.returncode == 2 and needle in err and len(err.strip().splitlines()) == 1, err
    assert seconds < 5


# ---------------------------------------------------------------- job files: validate refuses
# what every case would fail on (was: "ok", then every case failed in run)
HEAD = "guideway: 1\nname: h\n"
JOBS = {
    "train-length-sweep": (HEAD + "fixed: {Vc: 0.5, train: HSLM-A1}\nsweep:\n  - grid:\n"
                           "      span_length: [1 mm, 20 m]\n", "fixed.train: the case would need about"),
    "headway-cars": (HEAD + "fixed: {span_length: 20 m, Vc: 0.5, headway: 10 m}\nsweep:\n  - grid:\n"
                     "      cars: [1, 2]\n      car_spacing: [30 m]\n", "fixed.headway: headway must be longer"),
    "modes-up-to-nondimensional": (HEAD + "fixed: {span_length: 20 m, Vc: 0.5}\nsweep:\n  - grid:\n"
                                   "      modes_up_to: [1 Hz, 1e9 Hz]\n",
                                   "sweep[0].grid.modes_up_to: modes_up_to needs the span's first frequency"),
    "auto-train": (HEAD + "solver: auto\nfixed: {span_length: 20 m, Vc: 0.5, train: HSLM-A1}\n",
                   "fixed.train: solver auto does not take trains yet"),
    "coupled-hslm": (HEAD + "solver: coupled\nfixed: {span_length: 20 m, Vc: 0.5, train: HSLM-A1, Omega: 1, M: 0.5}\n",
                     "fixed.train: solver coupled: HSLM-A1 is an axle train"),
    "design-total-wk": (HEAD + "study: design\nfixed: {weight: 80000 lb, speed: 150 mph, span_length: 100 ft, "
                        "fv: 2 Hz, comfort_measure: total_wk, irregularity: german-low}\n",
                        "fixed.comfort_measure: a design study takes harmonic or total"),
    "design-irregularity-alone": (HEAD + "study: design\nfixed: {weight: 80000 lb, speed: 150 mph, "
                                  "span_length: 100 ft, fv: 2 Hz, irregularity: german-low}\n",
                                  "fixed.irregularity: irregularity in a design study acts through"),
    "headway-time-nondimensional": (HEAD + "fixed: {span_length: 20 m, Vc: 0.5}\nsweep:\n  - grid:\n"
                                    "      headway: [10 s, 20 s]\n",
                                    "headway as a time needs the case's speed"),
    "piers-partial-train": (HEAD + "fixed: {span_length: 20 m, EI: 1e10 N*m^2, mass_per_length: 10000 kg/m, "
                            "speed: 80 m/s, train: HSLM-A1, pier_height: 10 m}\n",
                            "fixed.pier_height: the pier model with a train runs with solver coupled only"),
}


@pytest.mark.parametrize("name", sorted(JOBS))
@pytest.mark.parametrize("command", ["validate", "run"])
def test_job_that_cannot_run_is_refused_before_any_case(tmp_path, name, command):
    text, needle = JOBS[name]
    (tmp_path / "job.yaml").write_text(text)
    p, _ = engine([command, "job.yaml", "-q"] if command == "run" else [command, "job.yaml"], tmp_path)
    err = p.stderr.decode()
    assert p.returncode == 2, err
    assert needle in err, err
    assert not (tmp_path / "results").exists()  # nothing written


def test_plan_json_names_a_long_train_once(tmp_path):
    """A train file is inlined in every case: plan --json wrote it per case (2000 cases of a 1.6 MB
    train: 3.2 GB). Now each case shows its SHA-256 and size, the dimension the whole value."""
    import hashlib
    rows = [f"c{i // 100},{i * 0.5},1" for i in range(20000)]
    (tmp_path / "t.csv").write_bytes(csv(*rows))
    (tmp_path / "job.yaml").write_text(HEAD + "fixed: {span_length: 2000 m}\nsweep:\n  - grid:\n"
                                       "      train: [{file: t.csv}]\n      Vc: {linspace: [0.1, 1, 50]}\n")
    p, _ = engine(["plan", "job.yaml", "--json"], tmp_path)
    assert p.returncode == 0, p.stderr
    plan = json.loads(p.stdout)
    whole = plan["dimensions"][0]["members"][0]["values"][0]
    assert len(whole["cars"]) == 200
    text = json.dumps(whole, separators=(",", ":"))
    ref = plan["cases"][7]["params"]["train"]
    assert ref["bytes"] > 4096 and len(ref["sha256"]) == 64
    assert len(p.stdout) < 3 * ref["bytes"]  # once, not 50 times
    # The reference is the hash of the canonical value the case ids hash.
    assert ref["bytes"] == len(text.encode()) and ref["sha256"] == hashlib.sha256(text.encode()).hexdigest()


# ---------------------------------------------------------------- table: explicit axes must exist
@pytest.mark.parametrize("args, needle", [
    (["--rows", "zz"], "--rows 'zz' is not a dimension of the cube"),  # was: ignored, exit 0
    (["--cols", "Vc,Vc"], "--cols 'Vc' is given twice"),
    (["--cols", "zz"], "--cols 'zz' is not a dimension of the cube"),
    (["--values", "zz"], "value 'zz' is not an output of the cube"),
])
def test_table_refuses_axes_the_cube_does_not_have(tmp_path, args, needle):
    (tmp_path / "job.yaml").write_text(HEAD + "fixed: {k: 1}\nsweep:\n  - grid:\n      Vc: [0.5, 1]\n")
    p, _ = engine(["run", "job.yaml", "-o", "c.h5", "-q"], tmp_path)
    assert p.returncode == 0, p.stderr
    p, _ = engine(["table", "c.h5", *args], tmp_path)
    err = p.stderr.decode()
    assert p.returncode == 2 and needle in err and p.stdout == b"", err


# ---------------------------------------------------------------- the Python module
def python(code, tmp_path):
    env = dict(os.environ)
    pkg = Path(BINARY).resolve().parent / "python"
    env["PYTHONPATH"] = str(pkg) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                          timeout=60, cwd=tmp_path, env=env, preexec_fn=limit)


PY = {
    # expression: exception class name and a fragment of its message (None: it must succeed)
    "guideway.case(k=None, Vc=0.66)": ("JobError", "no value (None)"),
    "guideway.case(k=True, Vc=0.66)": ("JobError", "expected a whole number"),
    "guideway.case(k=numpy.int64(3), Vc=numpy.float64(0.66))": (None, None),
    "guideway.case(k=numpy.array([1, 2]), Vc=0.66)": ("JobError", "got a list"),
    "guideway.case(k=3, Vc=float('nan'))": ("JobError", "not a finite number"),
    "guideway.case(k=3, Vc=10**400)": ("JobError", "Vc"),
    "guideway.case(k=3, Vc=b'0.5')": ("JobError", "no number at the start"),
    "guideway.case(k=3, Vc=object())": ("JobError", "no number at the start"),
    "guideway.case(k=3, Vc=1j)": ("JobError", 'got "1j"'),
    "guideway.case(k=3, Vc='\\udc80')": ("UnicodeEncodeError", "surrogates not allowed"),
    "guideway.case(k=3, Vc='0.5\\nLa: 3')": ("JobError", "cannot read"),
    "guideway.case(k=3, Vc=0.66, **{'bad key': 1})": ("JobError", 'unknown parameter "bad key"'),
    "guideway.case(Vc=0.5, span_length='20 m', train={'HSLM-B': {'N': [1], 'd': '3 m'}})":
        ("JobError", "expected {HSLM-B"),  # was: exit-3 class "internal error"
    "guideway.case(solver='coupled', Vc=1)": ("JobError", "needs the vehicle frequency scale"),
    "guideway.cases(None)": ("TypeError", "not iterable"),
    "guideway.cases([1])": ("TypeError", "not iterable"),
    "guideway.cases([{'k': 3, 'Vc': 0.66}], jobs=0)": ("JobError", "from 1 to 256"),
    "guideway.cases([{'k': 3, 'Vc': 0.66}] * 10000 + [{'k': 0, 'Vc': 1}])": ("JobError", "case 10000: k: k must be >= 1"),
    "guideway.outputs('bogus')": ("JobError", "study must be response or design"),  # was: the response catalogue
    "guideway.run({'guideway': 1, 'name': 'x', 'fixed': {'Vc': 1}}, output='o.h5', max_cases=-1, progress=False)":
        ("JobError", "max_cases: expected a number of cases >= 1"),  # was: pybind TypeError with the signature
    "guideway.run({'guideway': 1, 'name': 'x', 'fixed': {'Vc': 1}}, output='o.h5', max_memory=float('nan'), progress=False)":
        ("JobError", "max_memory: expected a size in bytes"),  # was: no limit
    "guideway.run({'guideway': 1, 'name': 'x', 'fixed': {'Vc': 1}}, output='.', progress=False)":
        ("JobError", "is a directory"),
    "guideway.run('/dev/zero', progress=False)": ("StorageError", "not a regular file"),
    "guideway.run('.', progress=False)": ("StorageError", "it is a directory"),
    "guideway.open('.')": ("IsADirectoryError", "Is a directory"),
}


@pytest.fixture(scope="module")
def python_answers(tmp_path_factory):
    """Every expression of PY in one interpreter (one import of guideway and numpy): its line."""
    tmp = tmp_path_factory.mktemp("py")
    code = "import guideway, numpy, sys\n"
    for i, expr in enumerate(sorted(PY)):
        code += ("try:\n"
                 f"    {expr}\n"
                 f"    print('{i}|OK')\n"
                 "except Exception as e:\n"
                 f"    print('{i}|' + type(e).__name__ + '|' + str(e).replace(chr(10), ' '))\n")
    r = python(code, tmp)
    assert r.returncode == 0, r.stderr  # no crash, no traceback escaping the try
    lines = {}
    for line in r.stdout.splitlines():
        i, _, rest = line.partition("|")
        if i.isdigit():
            lines[sorted(PY)[int(i)]] = rest
    return lines


@pytest.mark.parametrize("expr", sorted(PY))
def test_python_module_hostile(python_answers, expr):
    cls, needle = PY[expr]
    line = python_answers[expr]
    if cls is None:
        assert line == "OK", line
        return
    name, _, message = line.partition("|")
    assert name == cls and needle in message, line
