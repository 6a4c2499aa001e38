"""Plot and report scripts (issue 7) on cubes built by the engine.

Every test runs `guideway run` (GUIDEWAY_BINARY, default build/release/guideway) on a small job of
tests/data/jobs/plots-*.yaml, runs a script on the cube as a user would (a subprocess of Debian's
python), and compares what the script plotted (its --data-out JSON, and the matplotlib lines of the
figure it builds) with the cube's arrays read here directly with h5py: the dimension order from the
datasets' dimension scales, units converted with the factors written out below, independently of
scripts/guideway_cube.py. Where the report states a number the plotted curve must show, it is
checked too, with its source and tolerance.

Run: /usr/bin/python3 -m pytest tests/python/test_plots.py
"""

import html
import html.parser
import json
import math
import re
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "scripts"
JOBS = REPO / "tests" / "data" / "jobs"
PYTHON = sys.executable
BINARY = Path(os.environ.get("GUIDEWAY_BINARY", REPO / "build" / "release" / "guideway"))

sys.path.insert(0, str(SCRIPTS))
sys.path.insert(0, str(Path(__file__).resolve().parent))

# Unit factors (exact definitions: NIST SP 811).
FT = 0.3048
INCH = 0.0254
LBF = 4.4482216152605
MILE = 1609.344
YD3 = 0.9144**3
G0 = 9.80665


# ----------------------------------------------------------------------------- helpers


def engine_cube(tmp_path_factory, job_name, expect_rc=0):
    if not BINARY.exists():
        pytest.fail(f"no guideway binary at {BINARY}: build it (scripts/build.sh) or set GUIDEWAY_BINARY")
    out = tmp_path_factory.mktemp(job_name) / f"{job_name}.h5"
    r = subprocess.run([str(BINARY), "run", str(JOBS / f"{job_name}.yaml"), "-o", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == expect_rc, f"guideway run {job_name} exited {r.returncode}:\n{r.stdout}\n{r.stderr}"
    assert out.exists()
    return out


def script(name, *args, check=True):
    r = subprocess.run([PYTHON, str(SCRIPTS / name), *map(str, args)], capture_output=True, text=True,
                       timeout=300)
    if check:
        assert r.returncode == 0, f"{name} exited {r.returncode}:\n{r.stdout}\n{r.stderr}"
    return r


def dims_of(ds):
    """Names of the dimension scales of each axis (the contract's DIMENSION_LIST)."""
    return [ds.dims[i][0].name.rsplit("/", 1)[-1] for i in range(ds.ndim)]


def cube_slice(f, name, index, along):
    """1-D slice of dataset `name` along dimension `along`, at `index` (dim name -> int)."""
    ds = f[name]
    dims = dims_of(ds)
    assert along in dims, f"{name} has no dimension {along}: {dims}"
    sl = tuple(slice(None) if d == along else index[d] for d in dims)
    return np.asarray(ds[sl], dtype=float)


def load_json(path):
    with open(path) as fh:
        return json.load(fh)


def arr(values):
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def assert_same(a, b, rtol=1e-12, what=""):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} and {b.shape}"
    assert np.array_equal(np.isnan(a), np.isnan(b)), f"{what}: NaN in different places"
    m = ~np.isnan(a)
    np.testing.assert_allclose(a[m], b[m], rtol=rtol, atol=0, err_msg=what)


def png_and_svg(png):
    png = Path(png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    svg = png.with_suffix(".svg")
    assert svg.exists() and b"<svg" in svg.read_bytes()[:2000], f"{svg} is not an SVG"


def figure_lines(module, argv):
    """Lines (label, x, y) of the figure the script builds for `argv`, from matplotlib itself."""
    args = module.parser().parse_args(argv)
    fig, payload = module.build(args)
    lines = []
    for ax in fig.axes:
        for line in ax.get_lines():
            lines.append((line.get_label(), np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)))
    import matplotlib.pyplot as plt

    plt.close(fig)
    return lines, payload


# ----------------------------------------------------------------------------- cubes


@pytest.fixture(scope="module")
def fig31(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-fig3-1")


@pytest.fixture(scope="module")
def hist(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-histories")


@pytest.fixture(scope="module")
def comfort(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-comfort")


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-design")


@pytest.fixture(scope="module")
def systems(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-systems-partial"), engine_cube(tmp_path_factory, "plots-systems-coupled")


@pytest.fixture(scope="module")
def failures(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-failures", expect_rc=1)  # contract: 1 = some cases failed


# ----------------------------------------------------------------------------- every script


@pytest.mark.parametrize("name", ["plot_response.py", "plot_histories.py", "plot_comfort.py",
                                  "plot_material.py", "report.py"])
def test_every_script_has_help(name):
    r = script(name, "--help")
    assert r.stdout.startswith("usage: " + name), r.stdout[:200]
    assert "-o" in r.stdout


# ----------------------------------------------------------------------------- response curves


def test_response_curves_are_the_cube_arrays(fig31, tmp_path):
    png, data = tmp_path / "ym.png", tmp_path / "ym.json"
    script("plot_response.py", fig31, "--y", "Ym", "--x", "Vc", "--curves", "k", "-o", png, "--svg",
           "--data-out", data)
    png_and_svg(png)
    d = load_json(data)
    with h5py.File(fig31, "r") as f:
        k = f["k"][()]
        vc = f["Vc"][()]
        assert dims_of(f["Ym"]) == ["k", "Vc"]  # job order (contract)
        assert len(d["series"]) == len(k) == 2
        for s in d["series"]:
            i = s["index"]["k"]
            assert s["label"] == f"k={int(k[i])}"
            assert_same(arr(s["x"]), vc, what="x = /Vc")
            assert_same(arr(s["y"]), cube_slice(f, "Ym", {"k": i}, "Vc"), what=f"Ym at k={k[i]}")
    # Seed section 3.2 / Fig. 3.1: quasi-static Ym = 1.0 on a single span and 0.70 on three spans
    # (point force, Vc < 0.5); the curve labelled k=1 must be the single-span one. 3 % tolerance.
    by_label = {s["label"]: arr(s["y"]) for s in d["series"]}
    assert by_label["k=1"][0] == pytest.approx(1.0, rel=0.03)
    assert by_label["k=3"][0] == pytest.approx(0.70, rel=0.03)
    # Seed Fig. 3.1: single-span peak 1.76 at Vc = 1.33 (5 %; the grid steps Vc by 0.05).
    x1 = arr(d["series"][0]["x"])
    assert by_label["k=1"].max() == pytest.approx(1.76, rel=0.05)
    assert x1[np.nanargmax(by_label["k=1"])] == pytest.approx(1.33, abs=0.1)


def test_response_figure_lines_match_the_data(fig31, tmp_path):
    import plot_response

    lines, payload = figure_lines(plot_response, [str(fig31), "--y", "Mtm", "-o", str(tmp_path / "m.png")])
    drawn = {label: (x, y) for label, x, y in lines}
    assert payload["x"]["name"] == "Vc"  # the default x axis of a Vc sweep
    for s in payload["series"]:
        x, y = drawn[s["label"]]
        assert_same(x, arr(s["x"]), what="Line2D x")
        assert_same(y, arr(s["y"]), what="Line2D y")
    # The quasi-static region and the resonance are marked on a Vc axis.
    labels = [label for label, _, _ in lines]
    assert "first-mode resonance (Vc = 2)" in labels


def test_response_trailing_span_dimension(fig31, tmp_path):
    data = tmp_path / "span.json"
    script("plot_response.py", fig31, "--y", "Ym_span", "--select", "k=3", "-o", tmp_path / "s.png",
           "--data-out", data)
    d = load_json(data)
    assert d["curve_dims"] == ["span"]
    with h5py.File(fig31, "r") as f:
        k3 = int(np.flatnonzero(f["k"][()] == 3)[0])
        assert dims_of(f["Ym_span"]) == ["k", "Vc", "span"]
        assert len(d["series"]) == 3
        for s in d["series"]:
            assert s["index"]["k"] == k3
            assert_same(arr(s["y"]), cube_slice(f, "Ym_span", {"k": k3, "span": s["index"]["span"]}, "Vc"),
                        what="Ym_span")
        # Ym is the maximum over spans (contract): the top of the three span curves.
        ym = cube_slice(f, "Ym", {"k": k3}, "Vc")
    top = np.nanmax(np.vstack([arr(s["y"]) for s in d["series"]]), axis=0)
    np.testing.assert_allclose(top, ym, rtol=1e-9)


def test_response_bad_requests_name_the_problem(fig31, tmp_path):
    r = script("plot_response.py", fig31, "--y", "Nope", "-o", tmp_path / "x.png", check=False)
    assert r.returncode == 2 and "no output 'Nope'" in r.stderr
    r = script("plot_response.py", fig31, "--select", "k=5", "-o", tmp_path / "x.png", check=False)
    assert r.returncode == 2 and "k: no value near 5; values: 1, 3" in r.stderr
    assert not (tmp_path / "x.png").exists()


# ----------------------------------------------------------------------------- time histories


def test_history_panels_are_the_cube_histories(hist, tmp_path):
    png, data = tmp_path / "h.png", tmp_path / "h.json"
    script("plot_histories.py", hist, "--select", "k=1", "--kind", "deflections,accelerations,midspan",
           "-o", png, "--svg", "--data-out", data)
    png_and_svg(png)
    d = load_json(data)
    with h5py.File(hist, "r") as f:
        h = f["histories"]
        assert dims_of(h["Yof"]) == ["k", "Vc", "sample"]
        k1 = int(np.flatnonzero(f["k"][()] == 1)[0])
        names = {s["history"] for s in d["series"]}
        assert {"Yof", "Yor", "accel_front", "accel_rear", "midspan_deflection_span1"} <= names
        assert len({s["index"]["Vc"] for s in d["series"]}) == 2  # one column per Vc
        for s in d["series"]:
            assert s["index"]["k"] == k1
            idx = (s["index"]["k"], s["index"]["Vc"])
            xname = "passage_s" if s["kind"] == "midspan" else "s"
            x, y = h[xname][idx], h[s["history"]][idx]
            keep = np.isfinite(x) & np.isfinite(y)
            assert keep.sum() > 50
            assert_same(arr(s["x"]), x[keep], what=f"{xname} of {s['history']}")
            assert_same(arr(s["y"]), y[keep], what=s["history"])
        # The steady histories cover one unit: s from 0 to (almost) k = 1 (seed Figs. 3.12-3.15).
        s_axis = [arr(s["x"]) for s in d["series"] if s["kind"] == "deflections"][0]
        assert s_axis[0] == pytest.approx(0.0, abs=1e-9) and 0.95 <= s_axis[-1] <= 1.0


def test_history_deflections_match_figure_3_12(hist, tmp_path):
    """Seed 3.3, Fig. 3.12 (La = 0.8, Lp = 0, xi_m = 0, single span): at Vc = 1 the front
    suspension deflection reaches -0.8 and the rear -0.7; at Vc = 2 the front -0.4 and the rear
    -0.78 (values read off the figure's text; 10 % tolerance)."""
    data = tmp_path / "h.json"
    script("plot_histories.py", hist, "--select", "k=1", "-o", tmp_path / "h.png", "--data-out", data)
    d = load_json(data)
    with h5py.File(hist, "r") as f:
        vc = f["Vc"][()]
    got = {(float(vc[s["index"]["Vc"]]), s["history"]): np.nanmin(arr(s["y"])) for s in d["series"]}
    assert got[(1.0, "Yof")] == pytest.approx(-0.8, rel=0.10)
    assert got[(1.0, "Yor")] == pytest.approx(-0.7, rel=0.10)
    assert got[(2.0, "Yof")] == pytest.approx(-0.4, rel=0.10)
    assert got[(2.0, "Yor")] == pytest.approx(-0.78, rel=0.10)


def test_history_tau_axis(hist, tmp_path):
    data = tmp_path / "t.json"
    script("plot_histories.py", hist, "--select", "k=3", "--select", "Vc=2", "--tau", "-o",
           tmp_path / "t.png", "--data-out", data)
    d = load_json(data)
    with h5py.File(hist, "r") as f:
        for s in d["series"]:
            x = f["histories/s"][(s["index"]["k"], s["index"]["Vc"])]
            x = x[np.isfinite(x)]
            # tau = 2 pi s / Vc (seed 3.3: the front pad is at s = Vc tau / 2 pi)
            assert_same(arr(s["x"]), 2 * math.pi * x / 2.0, rtol=1e-12, what="tau")


def test_coupled_against_partial_histories(systems, tmp_path):
    partial, coupled = systems
    data = tmp_path / "c.json"
    script("plot_histories.py", partial, "--compare", coupled, "--kind", "accelerations,forces,deflections",
           "--g", "-o", tmp_path / "c.png", "--data-out", data)
    d = load_json(data)
    with h5py.File(partial, "r") as fp, h5py.File(coupled, "r") as fc:
        for s in d["series"]:
            f = fp if s["cube"] == str(partial) else fc
            idx = (s["index"]["zip1"],)
            m = f["M"][idx[0]]
            omega = f["Omega"][idx[0]]
            x = f["histories/s"][idx]
            if s["constant"]:  # the constant force model: P/W = 1/2 (seed 3.2)
                assert f is fp and s["kind"] == "forces"
                np.testing.assert_array_equal(arr(s["y"]), 0.5)
                continue
            y = f["histories"][s["history"]][idx]
            keep = np.isfinite(x) & np.isfinite(y)
            # accelerations in g: omega_v^2 y* / g = 2 M / Omega^2 (physics.md 5, seed Table 2.1)
            factor = 2 * m / omega**2 if s["kind"] == "accelerations" else 1.0
            assert_same(arr(s["x"]), x[keep], what="s")
            assert_same(arr(s["y"]), y[keep] * factor, rtol=1e-9, what=f"{s['history']} of {f.filename}")
        kinds = {(s["kind"], s["cube"] == str(coupled)) for s in d["series"]}
        assert ("forces", True) in kinds and ("accelerations", True) in kinds and ("accelerations", False) in kinds


# ----------------------------------------------------------------------------- comfort


def test_comfort_points_are_the_cube_rms_in_g_and_hz(comfort, tmp_path):
    png, data = tmp_path / "c.png", tmp_path / "c.json"
    script("plot_comfort.py", comfort, "-o", png, "--svg", "--data-out", data)
    png_and_svg(png)
    d = load_json(data)
    # The job's fixed values (tests/data/jobs/plots-comfort.yaml), converted here.
    W, ls, EI, fv = 80000 * LBF, 100 * FT, 9.5e12 * LBF * INCH**2, 2.0
    ystar = 2 * W * ls**3 / (math.pi**4 * EI)  # seed Table 2.1
    to_g = (2 * math.pi * fv) ** 2 * ystar / G0
    with h5py.File(comfort, "r") as f:
        speeds = f["speed"][()]
        assert f["speed"].attrs["units"] in ("m/s", b"m/s")
        assert len(d["series"]) == 2 * len(speeds)
        for s in d["series"]:
            i = s["index"]["speed"]
            assert s["label"] == f"speed={speeds[i] / 0.44704:.4g} mph, {s['end']}"
            assert_same(arr(s["x"]), cube_slice(f, "freq_ratio", {"speed": i}, "harmonic") * fv, rtol=1e-12,
                        what="f_i = freq_ratio * fv")
            assert_same(arr(s["y"]), cube_slice(f, f"rms_{s['end']}", {"speed": i}, "harmonic") * to_g,
                        rtol=1e-9, what="rms in g")
        # Harmonic i of a k = 3 unit is at i v / (k l_s) Hz (seed eq. 3.7, omega_i = 2 pi i v / k l_s).
        top = int(np.argmax(speeds))
        s150 = [s for s in d["series"] if s["index"]["speed"] == top][0]
        np.testing.assert_allclose(arr(s150["x"]), np.arange(1, 7) * speeds[top] / (3 * ls), rtol=1e-9)
    # The comfort curve is the dot-tlv-1975 reconstruction of Fig. 4.1: 0.040 g from 3 to 12 Hz,
    # 0.040 sqrt(3/f) below, 0.040 f/12 above.
    fc, lim = arr(d["comfort"]["f_hz"]), arr(d["comfort"]["limit_g"])
    want = np.where(fc < 3, 0.040 * np.sqrt(3 / fc), np.where(fc > 12, 0.040 * fc / 12, 0.040))
    np.testing.assert_allclose(lim, want, rtol=1e-12)
    # Seed 4.2 / Fig. 4.4 on the Table 4.4 guideway: the design speed, 150 mph, is limited by the
    # rear rms at the single-span crossing frequency (harmonic 3, 2.2 Hz), 0.045 g in the report;
    # at lower speeds every rms stays below it. 15 % (the report read Fig. 4.1 off a plot).
    rear150 = arr([s for s in d["series"] if s["index"]["speed"] == top and s["end"] == "rear"][0]["y"])
    assert int(np.nanargmax(rear150)) == 2
    assert rear150[2] == pytest.approx(0.045, rel=0.15)
    others = [np.nanmax(arr(s["y"])) for s in d["series"] if s["index"]["speed"] != top]
    assert max(others) < rear150[2]


def test_comfort_curve_definition():
    import guideway_cube as gc

    # physics.md section 6 / seed Fig. 4.1 reconstruction, at the corners and on each branch.
    np.testing.assert_allclose(gc.comfort_limit([0.75, 3.0, 6.0, 12.0, 24.0]),
                               [0.080, 0.040, 0.040, 0.040, 0.080], rtol=1e-12)
    np.testing.assert_allclose(gc.comfort_limit([2.2], scale=1.5), [1.5 * 0.040 * math.sqrt(3 / 2.2)])
    with pytest.raises(gc.CubeError, match="unknown comfort specification 'iso'"):
        gc.comfort_limit(3.0, "iso")


# ----------------------------------------------------------------------------- design material


def test_material_curves_are_the_cube_designs(design, tmp_path):
    png, data = tmp_path / "m.png", tmp_path / "m.json"
    script("plot_material.py", design, "-o", png, "--svg", "--data-out", data)
    png_and_svg(png)
    d = load_json(data)
    assert d["panel_dim"] == "weight" and d["curve_dims"] == ["k", "fv"]
    assert d["y"]["units"] == "yd^3/mi" and d["x"]["units"] == "ft"
    per = YD3 / MILE  # one cubic yard per mile in m^3/m
    with h5py.File(design, "r") as f:
        assert dims_of(f["concrete_per_length"]) == ["weight", "fv", "k", "span_length"]
        assert len(d["series"]) == 2 * 2 * 2
        for s in d["series"]:
            ix = s["index"]
            assert_same(arr(s["x"]), f["span_length"][()] / FT, what="span length in ft")
            assert_same(arr(s["y"]), cube_slice(f, "concrete_per_length", ix, "span_length") / per,
                        rtol=1e-12, what="concrete in yd^3/mi")
            assert s["panel"] == ix["weight"]
            assert s["label"] == f"k={int(f['k'][ix['k']])}, fv={f['fv'][ix['fv']]:g} Hz"
            # Every design of this small job converges (status 1), so no curve has gaps.
            assert np.all(f["status"][ix["weight"], ix["fv"], ix["k"], :] == 1)


def test_material_figure_lines_and_si_units(design, tmp_path):
    import plot_material

    lines, payload = figure_lines(plot_material, [str(design), "--units", "si", "--y", "EI",
                                                  "--select", "weight=80000 lb", "-o", str(tmp_path / "e.png")])
    assert payload["panel_dim"] is None and payload["y"]["units"] == "N m^2"
    with h5py.File(design, "r") as f:
        w80 = int(np.argmin(np.abs(f["weight"][()] - 80000 * LBF)))
        drawn = {label: (x, y) for label, x, y in lines}
        for s in payload["series"]:
            assert s["index"]["weight"] == w80
            x, y = drawn[s["label"]]
            assert_same(x, f["span_length"][()], what="Line2D x in m")
            assert_same(y, cube_slice(f, "EI", s["index"], "span_length"), what="Line2D y = EI")


# ----------------------------------------------------------------------------- report


class _Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.links, self.scripts, self.rows, self._row, self._cell = [], [], 0, [], None, None
        self.table = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a["src"])
        if tag == "a":
            self.links.append(a.get("href", ""))
        if tag in ("script", "link", "iframe"):
            self.scripts += 1
        if tag == "table" and "cases" in (a.get("class") or ""):
            self.table = 1
        if tag == "tr" and self.table:
            self._row = []
        if tag in ("td", "th") and self._row is not None:
            self._cell = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell)
            self._cell = None
        if tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None
        if tag == "table":
            self.table = 0


def parse_page(path):
    page = _Page()
    page.feed(Path(path).read_text(encoding="utf-8"))
    return page


def sci(text):
    """'9.5×10¹²' style cells ('9.5×1012' once the <sup> tag is dropped) -> float."""
    text = text.strip()
    if "×10" in text:
        mant, exp = text.split("×10")
        return float(mant) * 10.0 ** int(exp)
    return float(text.replace(",", ""))


def test_report_design_table_and_figures(design, tmp_path):
    out = tmp_path / "report"
    script("report.py", design, "-o", out)
    page = parse_page(out / "index.html")
    text = (out / "index.html").read_text()
    assert "<style>" in text and page.scripts == 0
    assert not any(s.startswith(("http:", "https:", "//", "/")) for s in page.images + page.links)
    assert page.images == ["material-concrete_per_length.png", "material-EI.png"]
    for img in page.images:
        assert (out / img).read_bytes()[:4] == b"\x89PNG"
    head, rows = page.rows[0], page.rows[1:]
    assert head[:4] == ["weight [lb]", "fv [Hz]", "k", "span_length [ft]"]
    col = {h.split(" [")[0]: i for i, h in enumerate(head)}
    assert head[col["EI"]] == "EI [lb in^2]" and head[col["concrete"]] == "concrete [yd^3/mi]"
    with h5py.File(design, "r") as f:
        assert len(rows) == f["status"].size == 16
        cells = list(np.ndindex(*f["status"].shape))  # C order = the table's row order
        for row, cell in zip(rows, cells):
            assert float(row[0]) == pytest.approx(f["weight"][cell[0]] / LBF, rel=1e-4)
            assert float(row[3]) == pytest.approx(f["span_length"][cell[3]] / FT, rel=1e-4)
            assert sci(row[col["EI"]]) == pytest.approx(f["EI"][cell] / (LBF * INCH**2), rel=1e-3)
            assert float(row[col["h"]]) == pytest.approx(f["height"][cell] / FT, rel=1e-3)
            assert sci(row[col["concrete"]]) == pytest.approx(f["concrete_per_length"][cell] / (YD3 / MILE), rel=1e-3)
            ratio = f["deflection_ratio"][cell]
            assert row[col["y_m / l_s"]] == f"1/{1 / ratio:,.0f}"
            assert row[-1] == "done"


def test_report_response_cube(fig31, hist, tmp_path):
    out = tmp_path / "r"
    script("report.py", fig31, "-o", out, "--svg")
    page = parse_page(out / "index.html")
    assert page.images == ["response-Ym.png", "response-Mtm.png"]
    assert all((out / p).with_suffix(".svg").exists() for p in page.images)
    with h5py.File(fig31, "r") as f:
        assert len(page.rows) - 1 == f["status"].size
    out2 = tmp_path / "h"
    script("report.py", hist, "-o", out2)
    assert "histories.png" in parse_page(out2 / "index.html").images


def test_failed_case_is_a_gap_and_listed_in_the_report(failures, tmp_path):
    data = tmp_path / "f.json"
    script("plot_response.py", failures, "-o", tmp_path / "f.png", "--data-out", data)
    d = load_json(data)
    assert d["x"] == {"name": "Vc", "dim": "zip1", "units": "", "si_factor": 1.0}  # a zip member as x
    (s,) = d["series"]
    with h5py.File(failures, "r") as f:
        status = f["status"][()]
        assert list(status) == [1, 2]
        assert_same(arr(s["x"]), f["Vc"][()], what="Vc member of zip1")
        assert s["y"][1] is None and s["y"][0] == pytest.approx(f["Ym"][0], rel=1e-12)
        message = f["error"][1].decode() if isinstance(f["error"][1], bytes) else f["error"][1]
        case_id = f["case_id"][1].decode() if isinstance(f["case_id"][1], bytes) else f["case_id"][1]
    assert "steady state not reached" in message
    out = tmp_path / "r"
    script("report.py", failures, "-o", out)
    text = (out / "index.html").read_text()
    assert "1 done, 1 failed, 0 pending" in text
    assert f"<code>{case_id}</code>" in text and html.escape(message) in text


# ----------------------------------------------------------------------------- the reader itself


def test_reader_agrees_with_xarray(fig31, design):
    import guideway_cube as gc
    import xarray as xr

    for path, name in ((fig31, "Ym_span"), (design, "concrete_per_length")):
        cube = gc.Cube.open(str(path))
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            assert list(ds[name].dims) == cube.outputs[name].dims
            np.testing.assert_array_equal(ds[name].values, cube.outputs[name].data)


def test_reader_follows_the_contract_on_a_hand_written_cube(tmp_path):
    """Layouts a small engine job may not produce: a zip block with a numeric and a text member,
    failed and pending cells, no writer-specific attributes."""
    import guideway_cube as gc
    import plot_response
    import synthetic_cube as sc

    path = tmp_path / "zip.h5"
    vc = np.array([0.5, 1.0, 1.5])
    ym = np.array([[1.0, 1.2, 1.6], [0.8, np.nan, 1.1]])
    sc.write(path, [("zip1", {"span_length": ([30.48, 45.72], "m"), "section": (["twin_i_beam", "box"], None)}),
                    ("Vc", vc, "1")], {"Ym": (ym, None, "1")},
             status=[[1, 1, 1], [1, 2, 0]], errors=[["", "", ""], ["", "diverged", ""]],
             attrs={"study": "response", "solver": "partial",
                    "job_yaml": "sweep:\n  - zip: {span_length: [100 ft, 150 ft], section: [twin_i_beam, box]}\n"
                                "  - grid: {Vc: [0.5, 1.0, 1.5]}\n"})
    cube = gc.Cube.open(str(path))
    assert [d.name for d in cube.dims] == ["zip1", "Vc"]
    assert [c.name for c in cube.dims[0].coords] == ["span_length", "section"]
    assert cube.counts() == {"done": 4, "failed": 1, "pending": 1}
    assert cube.index_for("span_length", "150 ft") == 1 and cube.index_for("section", "box") == 1
    lines, payload = figure_lines(plot_response, [str(path), "--units", "us", "-o", str(tmp_path / "z.png")])
    labels = [s["label"] for s in payload["series"]]
    assert labels == ["span_length=100 ft, section=twin_i_beam", "span_length=150 ft, section=box"]
    assert_same(arr(payload["series"][1]["y"]), ym[1], what="a failed cell stays a gap")


# ----------------------------------------------------------------------------- issue 11.8


@pytest.fixture(scope="module")
def comfort_many(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-comfort-many")


@pytest.fixture(scope="module")
def hist_novehicle(tmp_path_factory):
    return engine_cube(tmp_path_factory, "plots-histories-novehicle")


def _built(module, argv):
    args = module.parser().parse_args(argv)
    fig, payload = module.build(args)
    return fig, payload


def test_comfort_many_cases_short_legend_distinct_colours_inside_the_figure(comfort_many, tmp_path):
    """26 speeds gave 26 legend entries with repeating colours (C0..C9) and the comfort curve's
    entry cut off at the figure edge: now one colour per case from a colormap with a colour bar,
    a legend of the markers and the curve, and every legend entry inside the figure."""
    import plot_comfort
    import matplotlib.pyplot as plt

    fig, payload = _built(plot_comfort, [str(comfort_many), "-o", str(tmp_path / "c.png")])
    try:
        assert len({s["label"].rsplit(",", 1)[0] for s in payload["series"]}) == 26
        ax = fig.axes[0]
        legend = ax.get_legend()
        texts = [t.get_text() for t in legend.get_texts()]
        assert len(texts) <= 10, texts
        assert any("dot-tlv-1975" in t for t in texts), texts  # the comfort curve's entry
        colours = {tuple(np.round(line.get_color() if not isinstance(line.get_color(), str)
                                  else plt.matplotlib.colors.to_rgba(line.get_color()), 6))
                   for line in ax.get_lines() if line.get_label().endswith((", front", ", rear"))}
        assert len(colours) == 26, f"{len(colours)} distinct colours for 26 cases"
        assert any(hasattr(a, "_colorbar") for a in fig.axes), "no colour bar for the cases"
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        fb = fig.bbox
        lb = legend.get_window_extent(renderer)
        assert lb.x0 >= fb.x0 - 1 and lb.x1 <= fb.x1 + 1 and lb.y0 >= fb.y0 - 1 and lb.y1 <= fb.y1 + 1, \
            f"legend {lb} outside the figure {fb}"
        for t in legend.get_texts():
            tb = t.get_window_extent(renderer)
            assert tb.x1 <= fb.x1 + 1, f"legend entry {t.get_text()!r} cut off at the right edge"
    finally:
        plt.close(fig)


def test_comfort_harmonics_are_points_not_a_zigzag(comfort, tmp_path):
    """Harmonics are separate frequencies: markers without a line joining them."""
    import plot_comfort

    import matplotlib.pyplot as plt

    fig, _ = _built(plot_comfort, [str(comfort), "-o", str(tmp_path / "c.png")])
    try:
        series = [l for l in fig.axes[0].get_lines() if l.get_label().endswith((", front", ", rear"))]
        assert len(series) == 10  # 5 speeds x front, rear
        for line in series:
            assert line.get_linestyle() in ("None", "none", ""), (line.get_label(), line.get_linestyle())
            assert line.get_marker() not in (None, "None", "none", "")
    finally:
        plt.close(fig)


def test_histories_without_accelerations_exit_nonzero_naming_why(hist_novehicle, tmp_path):
    """`--kind deflections,accelerations --select k=3` on a cube without acceleration histories drew
    empty acceleration panels and exited 0; now it exits 2 with the reason and writes nothing."""
    out = tmp_path / "h.png"
    r = script("plot_histories.py", hist_novehicle, "--kind", "deflections,accelerations", "--select", "k=3",
               "-o", out, check=False)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "accel_front" in r.stderr and "Omega" in r.stderr, r.stderr
    assert not out.exists()
    ok = script("plot_histories.py", hist_novehicle, "--kind", "deflections", "--select", "k=3", "-o", out)
    assert ok.returncode == 0 and out.exists()


def test_every_figure_script_refuses_an_empty_figure(failures, tmp_path):
    """A panel with nothing finite in it is an error for every figure script (shared check)."""
    import guideway_cube as gc
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2)
    a.plot([0, 1], [1, 2])
    b.plot([0, 1], [np.nan, np.nan])
    b.set_title("accelerations")
    gc.reference_line(b, 0.0)
    with pytest.raises(gc.CubeError, match="accelerations"):
        gc.check_every_panel_drawn(fig)
    plt.close(fig)
    # The failed cube's second case: plot_comfort needs rms outputs the job did not ask for.
    r = script("plot_comfort.py", failures, "-o", tmp_path / "c.png", check=False)
    assert r.returncode == 2 and r.stderr.startswith("error:"), (r.returncode, r.stderr)


class _Tables(html.parser.HTMLParser):
    """Tables of a page: [(classes of the enclosing div, table class, [heading texts])], and the
    order of the h2 headings."""

    def __init__(self):
        super().__init__()
        self.tables, self.h2, self._div, self._in_th, self._in_h2, self._cur = [], [], [], False, False, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "div":
            self._div.append(a.get("class", ""))
        elif tag == "table":
            self._cur = (self._div[-1] if self._div else "", a.get("class", ""), [])
            self.tables.append(self._cur)
        elif tag == "th":
            self._in_th = True
            if self._cur is not None:
                self._cur[2].append("")
        elif tag == "h2":
            self._in_h2 = True
            self.h2.append("")

    def handle_endtag(self, tag):
        if tag == "div" and self._div:
            self._div.pop()
        elif tag == "th":
            self._in_th = False
        elif tag == "h2":
            self._in_h2 = False

    def handle_data(self, data):
        if self._in_th and self._cur is not None:
            self._cur[2][-1] += data
        if self._in_h2:
            self.h2[-1] += data


def _report(cube, out):
    script("report.py", cube, "-o", out)
    page = (Path(out) / "index.html").read_text()
    p = _Tables()
    p.feed(page)
    return page, p


def test_report_design_table_fits_the_page(design, tmp_path):
    """The design table was wider than the page and its `converged` column clipped: it now sits in
    a block that scrolls sideways inside the page (CSS overflow-x: auto), every column present."""
    page, p = _report(design, tmp_path / "r")
    cases = [t for t in p.tables if t[1] == "cases"]
    assert len(cases) == 1
    div, _, heads = cases[0]
    assert div == "wide", div
    assert re.search(r"div\.wide\s*\{[^}]*overflow-x:\s*auto", page), "no sideways scrolling for wide tables"
    assert re.search(r"div\.wide\s*\{[^}]*max-width:\s*100%", page)
    assert heads[-2:] == ["converged", "status"], heads


def test_report_response_table_has_units_solver_and_follows_the_figures(fig31, tmp_path):
    """Response tables had no units and no solver_used column and came before the figures."""
    page, p = _report(fig31, tmp_path / "r")
    heads = [t for t in p.tables if t[1] == "cases"][0][2]
    assert "Ym [y*]" in heads and "Mtm [2 W l_s / pi^2]" in heads, heads
    assert "solver_used" in heads, heads
    assert not [h for h in heads if h.startswith("Ym_m")], "all-NaN SI companions are left out: " + str(heads)
    assert p.h2.index("Figures") < p.h2.index("Cases"), p.h2
    assert page.index("<h2>Figures</h2>") < page.index('<table class="cases">')
