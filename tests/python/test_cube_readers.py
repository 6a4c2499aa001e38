"""The result cube is readable by h5py, xarray (engine="h5netcdf") and ncdump, with the layout of
contract.md "Result cube": one dimension scale per grid key, a zip block as one dimension with its
members as coordinates, trailing harmonic/span dimensions, status flags, provenance attributes.
Drives the real `guideway run` binary on small job files."""
import os
import shutil
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

from engine_binary import guideway_binary

ROOT = Path(__file__).resolve().parents[2]


SWEEP_JOB = """guideway: 1
name: readers
study: response
solver: partial
fixed:
  La: 0.0
  Lp: 0.0
sweep:
  - grid:
      k: [1, 2]
      Vc: {from: 0.25, to: 1.0, step: 0.25}
  - zip:
      xi_m: [0.0, 0.02, 0.05]
      M: [0.0, 0.1, 0.2]
"""

SCALAR_JOB = """guideway: 1
name: single
study: response
solver: partial
fixed:
  k: 1
  Vc: 0.5
  La: 0.0
  Lp: 0.0
"""


def run_job(tmp_path, text, name):
    job = tmp_path / f"{name}.yaml"
    job.write_text(text)
    out = tmp_path / "results" / f"{name}.h5"
    proc = subprocess.run([guideway_binary(), "run", str(job), "-o", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 1), proc.stderr
    assert out.exists()
    return job, out


@pytest.fixture(scope="module")
def sweep_cube(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("readers")
    return run_job(tmp, SWEEP_JOB, "readers")


def test_h5py_layout(sweep_cube):
    job, path = sweep_cube
    with h5py.File(path, "r") as f:
        # Provenance (contract.md root attributes).
        assert int(f.attrs["guideway_format"]) == 1
        for key in ("engine_version", "git_commit", "job_sha256", "job_yaml", "created", "study",
                    "solver"):
            assert key in f.attrs, key
        assert f.attrs["job_yaml"] == job.read_text()
        assert f.attrs["study"] == "response"
        assert len(f.attrs["job_sha256"]) == 64
        assert f.attrs["created"].endswith("Z")
        # Grid keys are dimension scales with SI values and units; the zip block is one dimension.
        assert list(f["k"][...]) == [1.0, 2.0]
        np.testing.assert_allclose(f["Vc"][...], [0.25, 0.5, 0.75, 1.0], rtol=0, atol=1e-12)
        assert f["Vc"].attrs["units"] == "1"
        assert h5py.h5ds.is_scale(f["Vc"].id)
        assert h5py.h5ds.is_scale(f["zip1"].id)
        assert list(f["zip1"][...]) == [0, 1, 2]
        np.testing.assert_allclose(f["xi_m"][...], [0.0, 0.02, 0.05])
        assert f["xi_m"].dims[0][0].name == "/zip1"
        # Outputs: sweep dims in job order, trailing harmonic/span, float64, units + long_name.
        ym = f["Ym"]
        assert ym.shape == (2, 4, 3)
        assert ym.dtype == np.float64
        assert "units" in ym.attrs and "long_name" in ym.attrs
        assert [d[0].name for d in ym.dims] == ["/k", "/Vc", "/zip1"]
        af = f["af"]
        assert af.shape[:3] == (2, 4, 3)
        assert af.dims[3][0].name == "/harmonic"
        assert list(f["harmonic"][...]) == list(range(1, af.shape[3] + 1))
        ym_span = f["Ym_span"]
        assert ym_span.dims[3][0].name == "/span"
        assert ym_span.shape[3] == 2  # k up to 2 spans
        # k = 1 cases have one span: the second span entry is NaN padding.
        assert np.all(np.isnan(ym_span[0, :, :, 1]))
        assert np.all(np.isfinite(ym_span[1, :, :, 1]))
        # Status flags.
        st = f["status"]
        assert st.dtype == np.uint8
        assert list(st.attrs["flag_values"]) == [0, 1, 2]
        assert st.attrs["flag_meanings"] == "pending done failed"
        assert np.all(st[...] == 1)
        assert f["case_id"].shape == (2, 4, 3)
        assert f["error"].shape == (2, 4, 3)
        assert f["solver_used"][0, 0, 0].decode() == "partial"


def test_xarray_h5netcdf_reads_it(sweep_cube):
    _, path = sweep_cube
    with xr.open_dataset(path, engine="h5netcdf") as ds, h5py.File(path, "r") as f:
        assert ds["Ym"].dims == ("k", "Vc", "zip1")
        assert ds["af"].dims == ("k", "Vc", "zip1", "harmonic")
        assert ds["Ym_span"].dims[-1] == "span"
        assert "xi_m" in ds.coords and ds["xi_m"].dims == ("zip1",)
        np.testing.assert_array_equal(ds["Ym"].values, f["Ym"][...])
        assert ds["Ym"].attrs["units"] == f["Ym"].attrs["units"]
        assert ds.attrs["study"] == "response"
        assert int(ds["status"].sel(k=2.0, Vc=0.5).values[0]) == 1
        assert isinstance(str(ds["case_id"].values[0, 0, 0]), str)


def test_ncdump_reads_the_header(sweep_cube):
    _, path = sweep_cube
    ncdump = shutil.which("ncdump")
    if ncdump is None:
        pytest.skip("ncdump not installed (apt-get install netcdf-bin)")
    proc = subprocess.run([ncdump, "-h", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    for line in ("k = 2 ;", "Vc = 4 ;", "zip1 = 3 ;", "double Ym(k, Vc, zip1) ;",
                 "ubyte status(k, Vc, zip1) ;", 'status:flag_meanings = "pending done failed"'):
        assert line in proc.stdout, line


def test_zero_dimensional_job_gives_scalar_datasets(tmp_path):
    _, path = run_job(tmp_path, SCALAR_JOB, "single")
    with h5py.File(path, "r") as f:
        assert f["Ym"].shape == ()
        assert f["status"][()] == 1
        assert f["af"].ndim == 1
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds["Ym"].dims == ()
        assert np.isfinite(float(ds["Ym"]))
        assert ds["af"].dims == ("harmonic",)
    ncdump = shutil.which("ncdump")
    if ncdump:
        proc = subprocess.run([ncdump, "-h", str(path)], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 0, proc.stderr
        assert "double Ym ;" in proc.stdout


def test_status_command_reads_journal_and_cube(sweep_cube):
    _, path = sweep_cube
    proc = subprocess.run([guideway_binary(), "status", str(path)], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0
    assert "24 done, 0 failed, 0 pending of 24" in proc.stdout


DESIGN_JOB = """guideway: 1
name: design-small
study: design
fixed:
  weight: 80000 lb
  pad_length: 30 ft
  attachment_length: 50 ft
  fv: 1 Hz
  xi_v: 0.25
  K: 10
  Mu: 0
  Iv: 1
  span_length: 100 ft
  E: 5e6 psi
  density: 150 lb/ft^3
  xi_m: 0
  section: twin_i_beam
  comfort: dot-tlv-1975
sweep:
  - grid:
      speed: [150 mph, 300 mph]
      k: [1, 3]
"""


def test_cube_is_self_describing_cf_with_fixed_parameters_and_integers(tmp_path):
    """Issue 11 item 5 (the cube side): CF Conventions, title and history; fixed parameters as
    scalar coordinates that to_dataframe() carries as columns; integer quantities as int64; a
    real long_name and units on every numeric coordinate."""
    job, path = run_job(tmp_path, DESIGN_JOB, "design-small")
    with h5py.File(path, "r") as f:
        assert f.attrs["Conventions"] == "CF-1.8"
        assert "design-small" in f.attrs["title"]
        assert "guideway" in f.attrs["history"] and " run " in f.attrs["history"]
        for name in ("k", "iterations", "converged", "limiting_harmonic"):
            assert f[name].dtype == np.int64, name
        assert f["status"].dtype == np.uint8
        assert set(np.unique(f["converged"][...])) <= {0, 1}
        # Fixed parameters: scalar datasets in SI with units (80,000 lb = 355.86 kN).
        assert f["weight"].shape == () and f["weight"].attrs["units"] == "N"
        np.testing.assert_allclose(f["weight"][()], 80000 * 4.4482216152605, rtol=1e-12)
        assert f["section"][()].decode() == "twin_i_beam"
        for name in ("speed", "k", "weight", "span_length", "harmonic"):
            ln = f[name].attrs["long_name"]
            ln = ln.decode() if isinstance(ln, bytes) else ln
            assert ln and ln != name, (name, ln)
            assert "units" in f[name].attrs, name
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert "weight" in ds.coords and "span_length" in ds.coords
        df = ds[["EI", "f1", "iterations"]].to_dataframe().reset_index()
        assert len(df) == 4  # one row per case
        for column in ("speed", "k", "weight", "span_length", "E", "EI", "iterations"):
            assert column in df.columns, column
        assert (df["weight"] == ds["weight"].values).all()


def test_ncdump_shows_the_conventions(sweep_cube):
    _, path = sweep_cube
    ncdump = shutil.which("ncdump")
    if ncdump is None:
        pytest.skip("ncdump not installed (apt-get install netcdf-bin)")
    out = subprocess.run([ncdump, "-h", str(path)], capture_output=True, text=True, timeout=60).stdout
    assert ':Conventions = "CF-1.8"' in out
    assert "int64 k(k) ;" in out and "double La ;" in out


def test_export_writes_one_tidy_row_per_case(tmp_path):
    """Issue 11 item 5/9: `guideway export` csv|json|netcdf, one row per case with every
    coordinate and fixed parameter; numbers read back to the cube's doubles exactly."""
    import csv
    import json
    _, path = run_job(tmp_path, SWEEP_JOB, "readers")
    out = tmp_path / "readers.csv"
    p = subprocess.run([guideway_binary(), "export", str(path), "-o", str(out)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(out.open()))
    with h5py.File(path, "r") as f:
        ym = f["Ym"][...]
        assert len(rows) == ym.size == 24
        for column in ("k", "Vc", "xi_m", "M", "La", "Lp", "case_id", "status", "Ym", "Mtm"):
            assert column in rows[0], column
        # C order: k slowest, then Vc, then the zip (xi_m, M together).
        for i, row in enumerate(rows):
            a, b, c = np.unravel_index(i, ym.shape)
            assert float(row["Ym"]) == ym[a, b, c]
            assert float(row["Vc"]) == f["Vc"][b] and float(row["xi_m"]) == f["xi_m"][c]
            assert row["status"] == "done" and float(row["La"]) == 0.0
        af = f["af"][...]
    long_rows = list(csv.DictReader((tmp_path / "readers.harmonic.csv").open()))
    assert {"case_id", "harmonic", "af", "ar"} <= set(long_rows[0])
    assert len(long_rows) == int(np.sum(~np.isnan(af)))  # padding (NaN) rows left out
    # Re-exporting onto an existing file needs --force (output safety).
    p = subprocess.run([guideway_binary(), "export", str(path), "-o", str(out)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "--force" in p.stderr
    p = subprocess.run([guideway_binary(), "export", str(path), "--format", "json"],
                       capture_output=True, text=True, timeout=60)
    doc = json.loads(p.stdout)
    assert len(doc["cases"]) == 24 and doc["units"]["Vc"] == "1"
    assert doc["cases"][0]["Ym"] == float(ym[0, 0, 0]) and isinstance(doc["cases"][0]["af"], list)
    nc = tmp_path / "readers.nc"
    assert subprocess.run([guideway_binary(), "export", str(path), "--format", "netcdf", "-o", str(nc)],
                          capture_output=True, timeout=60).returncode == 0
    with xr.open_dataset(nc, engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds["Ym"].values, ym)
