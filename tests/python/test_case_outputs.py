"""Issue 10 outputs through the cube (h5py) and the scripts: the deck acceleration along the unit
(`deck_accel_envelope`, `deck_accel_envelope_g` on the `station` dimension), the support
reactions over time (`reaction_support0` ... `reaction_support<k>` histories against
`passage_s`, and `plot_histories.py --kind reactions`), and `modes_up_to` in a design study
(`modes_used`).

Run: GUIDEWAY_BINARY=build/release/guideway /usr/bin/python3 -m pytest -q tests/python/test_case_outputs.py
"""

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from engine_binary import guideway_binary  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
G0 = 9.80665  # m/s^2, standard gravity (CGPM 1901)

# Two-span dimensional guideway (docs/solvers.md "Modes by frequency", deck_accel_convergence.py).
DECK_JOB = """guideway: 1
name: deck-envelope
study: response
solver: partial
fixed:
  k: 2
  span_length: 100 ft
  EI: 2.5e12 lb*in^2
  mass_per_length: 3000 lb/ft
  weight: 120000 lb
  fv: 1 Hz
  xi_m: 0.01
  pad_length: 15 ft
  attachment_length: 50 ft
  modes: 6
sweep:
  - grid:
      speed: [100 mph, 150 mph]
outputs: [x_station, deck_accel_envelope, deck_accel_envelope_g, deck_accel_max, deck_accel_midspan]
"""

# Quasi-static passage (Vc = 0.01, 20 modes a span) of two pads W/2, 0.1 spans long.
REACTION_JOB = """guideway: 1
name: reactions
study: response
solver: partial
fixed:
  k: 3
  Vc: 0.01
  modes: 60
  xi_m: 0.05
  Lp: 0.1
sweep:
  - grid:
      La: [0.4, 0.6]
outputs: [histories, Ym, reaction_max]
"""


def run(*args, cwd=None):
    r = subprocess.run([guideway_binary(), *map(str, args)], capture_output=True, text=True,
                       timeout=600, cwd=cwd)
    assert r.returncode == 0, f"guideway {' '.join(map(str, args))} exited {r.returncode}:\n{r.stderr}"
    return r.stdout


def cube_of(tmp_path, text, name):
    job = tmp_path / f"{name}.yaml"
    job.write_text(text)
    out = tmp_path / f"{name}.h5"
    run("run", job, "-o", out, "--quiet")
    return out


def dims_of(ds):
    return [ds.dims[i][0].name.rsplit("/", 1)[-1] for i in range(ds.ndim)]


def test_deck_accel_envelope_in_the_cube(tmp_path):
    cube = cube_of(tmp_path, DECK_JOB, "deck")
    with h5py.File(cube, "r") as f:
        env, env_g = f["deck_accel_envelope"], f["deck_accel_envelope_g"]
        assert dims_of(env) == ["speed", "station"]
        assert env.attrs["units"] in ("m/s^2", b"m/s^2")
        assert env_g.attrs["units"] in ("1", b"1")
        x = f["x_station"][0]
        a, g = env[()], env_g[()]
        amax, mid = f["deck_accel_max"][()], f["deck_accel_midspan"][()]
    assert a.shape == (2, 41) and np.all(np.isfinite(a))
    np.testing.assert_allclose(g, a / G0, rtol=1e-15)
    # Every point deck_accel_max is taken over (stations and mid-spans) is a station (20 a span):
    # the envelope's maximum is deck_accel_max; at X = 0.5, 1.5 it is deck_accel_midspan.
    np.testing.assert_array_equal(a.max(axis=1), amax)
    for span, xm in enumerate((0.5, 1.5)):
        i = int(np.flatnonzero(x == xm)[0])
        np.testing.assert_allclose(a[:, i], mid[:, span], rtol=1e-12)
    # Rigid pinned supports do not move.
    for xs in (0.0, 1.0, 2.0):
        assert np.all(a[:, int(np.flatnonzero(x == xs)[0])] < 1e-9 * amax)
    # The cube holds what `guideway case` computes for the same case (150 mph, speed index 1).
    one = json.loads(run("case", "k=2", "span_length=100 ft", "EI=2.5e12 lb*in^2",
                         "mass_per_length=3000 lb/ft", "weight=120000 lb", "fv=1 Hz", "xi_m=0.01",
                         "pad_length=15 ft", "attachment_length=50 ft", "modes=6", "speed=150 mph",
                         "--json"))["outputs"]
    np.testing.assert_allclose(a[1], one["deck_accel_envelope"], rtol=1e-12)


def weight_on_unit(s, La, Lp, k):
    def on(c):
        lo, hi = np.maximum(0.0, c - 0.5 * Lp), np.minimum(k, c + 0.5 * Lp)
        return np.where(hi > lo, (hi - lo) / Lp, 0.0)
    return 0.5 * on(s) + 0.5 * on(s - La)


def test_reaction_histories_in_the_cube_and_the_plot(tmp_path):
    """Issue 10 must-show: in the quasi-static limit the reactions sum to the weight on the unit at
    every instant (mode acceleration, Craig & Kurdila 2006 section 11.5: the remainder is of order
    Vc; 1e-3 W at Vc = 0.01), read back from the cube's /histories."""
    cube = cube_of(tmp_path, REACTION_JOB, "reactions")
    with h5py.File(cube, "r") as f:
        h = f["histories"]
        names = sorted(n for n in h if n.startswith("reaction_support"))
        assert names == [f"reaction_support{j}" for j in range(4)]
        assert dims_of(h["reaction_support0"]) == ["La", "sample"]
        la = f["La"][()]
        s_all = h["passage_s"][()]
        R = np.stack([h[n][()] for n in names])  # support x La x sample
        rmax = f["reaction_max"][()]
    for i, La in enumerate(la):
        keep = np.isfinite(s_all[i])
        s = s_all[i][keep]
        assert s.size > 500
        total = R[:, i, keep].sum(axis=0)
        assert np.max(np.abs(total - weight_on_unit(s, La, 0.1, 3))) < 1e-3
        np.testing.assert_allclose(np.nanmax(R[:, i, :], axis=1), rmax[i], atol=1e-3)
    data = tmp_path / "r.json"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_histories.py"), cube, "--kind",
                        "reactions", "-o", tmp_path / "r.png", "--data-out", data],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    series = json.loads(data.read_text())["series"]
    assert {x["history"] for x in series} == set(names)
    with h5py.File(cube, "r") as f:
        h = f["histories"]
        for x in series:
            i = x["index"]["La"]
            keep = np.isfinite(h["passage_s"][i]) & np.isfinite(h[x["history"]][i])
            np.testing.assert_array_equal(np.array(x["x"], float), h["passage_s"][i][keep])
            np.testing.assert_array_equal(np.array(x["y"], float), h[x["history"]][i][keep])


def test_reactions_plot_names_what_is_missing(tmp_path):
    # Without a field output the histories carry no reactions: the plot says why and writes nothing.
    cube = cube_of(tmp_path, REACTION_JOB.replace("outputs: [histories, Ym, reaction_max]",
                                                  "outputs: [histories, Ym]"), "noreactions")
    png = tmp_path / "r.png"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_histories.py"), cube, "--kind",
                        "reactions", "-o", png], capture_output=True, text=True, timeout=300)
    assert r.returncode != 0 and "reaction_support" in r.stderr, r.stderr
    assert not png.exists()


def test_design_with_modes_up_to_records_the_count(tmp_path):
    """docs/design.md "Modes by frequency": a design job takes modes_up_to; modes_used is the
    count, the design equals the one with modes = modes_used (to 1e-12, test_case_outputs.cpp)."""
    text = (ROOT / "tests" / "data" / "jobs" / "good-design.yaml").read_text()
    text = text.replace("name: design-table-4-4", "name: design-modes-up-to")
    text = text.replace("  peak_limit: 0.07 g\n", "  peak_limit: 0.07 g\n  modes_up_to: 30 Hz\n")
    cube = cube_of(tmp_path, text, "design")
    with h5py.File(cube, "r") as f:
        used, f1, k = f["modes_used"][()], f["f1"][()], f["k"][()]
    assert np.all(np.isfinite(used)) and np.all(used >= 3)
    # More modes for a lower f1 (the same cutoff covers more of the spectrum), per k.
    for i in range(len(k)):
        order = np.argsort(f1[i])
        assert np.all(np.diff(used[i][order]) <= 0)
