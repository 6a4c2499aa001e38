"""Reading guideway result cubes: guideway.cube, the package's pure-Python cube reader.

Shared by the plotting and report scripts (scripts/*.py import it from the package; the old
name scripts/guideway_cube.py is an alias of this module) and by ``guideway.open``. It needs no
compiled code: without the extension guideway._core it reads units with the fallback table below;
with it, every unit conversion and the output names come from the engine's own tables (units.h,
the output catalogue), so the CLI and Python share one unit table (tests/python/test_module_units.py
checks the fallback agrees with the engine's).

A cube (docs/cube-format.md, contract.md "Result cube") is one HDF5 file per job:

* one dimension per swept grid key, a 1-D dataset ``/<param>`` made a dimension scale, SI values
  with a ``units`` attribute (text keys hold strings);
* a zip block is one dimension ``/zip<N>`` (a list block ``/list<N>``) with each member a 1-D
  coordinate dataset attached to it;
* every output ``/<name>`` is float64 over the sweep dimensions in job order, plus a trailing
  ``harmonic`` (1..n) or ``span`` (1..k) dimension where it has one; NaN where not computed;
* ``/status`` (0 pending, 1 done, 2 failed), ``/case_id``, ``/error``;
* time histories ``/histories/<name>`` over the sweep dimensions plus a trailing ``sample``;
* root attributes ``study``, ``solver``, ``job_yaml`` (the job text), ...

Dimensions are found from the datasets' dimension scales (``DIMENSION_LIST``), never from names
or positions alone, so a cube written by any conforming writer reads the same. Everything is read
into memory: cubes are small (a few MB at most).

The module also holds what several scripts share: display units (SI or US customary), the comfort
specifications drawn over acceleration plots, the figure writer, and the ``--data-out`` writer.
Debian's ``/usr/bin/python3`` only: numpy, h5py, PyYAML, matplotlib (Agg).
"""

from __future__ import annotations

import itertools
import json
import math
import os
import re
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import h5py
import numpy as np

try:  # the engine's tables when the extension is built; the reader works without it
    from . import _core as _engine
except ImportError:
    _engine = None

STANDARD_GRAVITY = 9.80665  # m/s^2, the engine's g (units.h kStandardGravity)
if _engine is not None:
    STANDARD_GRAVITY = _engine.standard_gravity

# --------------------------------------------------------------------------- comfort specifications


def _dot_tlv_1975(f_hz):
    """Permissible rms acceleration [g] of the ``dot-tlv-1975`` specification.

    A RECONSTRUCTION of the report's Fig. 4.1 (passenger comfort constraint, rms acceleration in a
    one-octave band against frequency), not a transcription: 0.040 g flat from 3 to 12 Hz,
    0.040 sqrt(3/f) below 3 Hz and 0.040 f/12 above 12 Hz. With it the engine reproduces the
    report's first design iteration (EI = 9.66e12 lb in^2 at Vc = 0.66) and Tables 5.2-5.4.
    """
    f = np.asarray(f_hz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        low = 0.040 * np.sqrt(3.0 / f)
    return np.where(f < 3.0, low, np.where(f > 12.0, 0.040 * f / 12.0, 0.040))


# Name -> (permissible rms acceleration in g as a function of frequency in Hz, description).
# This is the one place the scripts define a comfort curve.
COMFORT_SPECS: Dict[str, Tuple[Callable, str]] = {
    "dot-tlv-1975": (
        _dot_tlv_1975,
        "DOT TLV 1975 comfort spec (reconstruction of the report's Fig. 4.1)",
    ),
}


def comfort_limit(f_hz, name: str = "dot-tlv-1975", scale: float = 1.0):
    """Permissible rms acceleration in g at ``f_hz`` for the named specification."""
    if name not in COMFORT_SPECS:
        raise CubeError(
            f"unknown comfort specification {name!r}; built in: {', '.join(COMFORT_SPECS)}"
        )
    return scale * COMFORT_SPECS[name][0](f_hz)


# --------------------------------------------------------------------------- units

FT = 0.3048
INCH = 0.0254
MILE = 1609.344
LBF = 4.4482216152605
LBM = 0.45359237
PSI = LBF / INCH**2
YD3 = 0.9144**3

# SI unit of the cube -> (US unit, factor: value_us = value_si / factor).
_US_DISPLAY = {
    "m": ("ft", FT),
    "m/s": ("mph", 0.44704),
    "N": ("lb", LBF),
    "Pa": ("psi", PSI),
    "N m^2": ("lb in^2", LBF * INCH**2),
    "N*m^2": ("lb in^2", LBF * INCH**2),
    "kg/m": ("slug/ft", LBF / FT * 1.0 / FT),  # slug = lbf s^2 / ft
    "kg/m^3": ("lb/ft^3", LBM / FT**3),
    "m^4": ("in^4", INCH**4),
    "m^2": ("in^2", INCH**2),
    "m^3/m": ("yd^3/mi", YD3 / MILE),
    "m/s^2": ("g", STANDARD_GRAVITY),
}


def display_unit(si_unit: str, system: str) -> Tuple[str, float]:
    """(unit label, factor) so that displayed = si / factor, for system 'si' or 'us'."""
    if system == "us" and si_unit in _US_DISPLAY:
        return _US_DISPLAY[si_unit]
    return ("" if si_unit in ("1", "") else si_unit), 1.0


# Parsing the dimensional values of a job file's `fixed` block (a subset of the engine's units.h:
# what the scripts need to convert accelerations to g and harmonics to Hz).
_UNITS_BY_QUANTITY = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "km": 1e3, "ft": FT, "in": INCH, "mi": MILE},
    "speed": {"m/s": 1.0, "km/h": 1 / 3.6, "kph": 1 / 3.6, "mph": 0.44704, "ft/s": FT},
    "force": {"N": 1.0, "kN": 1e3, "MN": 1e6, "lb": LBF, "lbf": LBF, "lbs": LBF, "kip": 1e3 * LBF},
    "frequency": {"Hz": 1.0},
    "pressure": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "psi": PSI, "ksi": 1e3 * PSI},
    "rigidity": {
        "N*m^2": 1.0, "N m^2": 1.0, "kN*m^2": 1e3, "MN*m^2": 1e6,
        "lb*in^2": LBF * INCH**2, "lbf*in^2": LBF * INCH**2, "lb-in^2": LBF * INCH**2,
        "kip*in^2": 1e3 * LBF * INCH**2, "lb*ft^2": LBF * FT**2, "lbf*ft^2": LBF * FT**2,
    },
    "mass_per_length": {"kg/m": 1.0, "slug/ft": LBF / FT / FT, "lb/ft": LBM / FT, "lbm/ft": LBM / FT},
}
_QUANTITY_OF_KEY = {
    "span_length": "length", "pad_length": "length", "attachment_length": "length",
    "height": "length", "speed": "speed", "weight": "force", "fv": "frequency", "E": "pressure",
    "EI": "rigidity", "mass_per_length": "mass_per_length",
}


# The fallback tables' quantity names -> the engine's (units.h quantity_name).
_ENGINE_QUANTITY = {
    "length": "a length", "speed": "a speed", "force": "a force", "frequency": "a frequency",
    "pressure": "a pressure", "rigidity": "a flexural rigidity",
    "mass_per_length": "a mass per length",
}
# Python-only display labels spelled differently from the engine's unit symbols.
_ENGINE_SYMBOL = {"lb in^2": "lb*in^2"}
FALLBACK_UNITS_BY_QUANTITY = {q: dict(t) for q, t in _UNITS_BY_QUANTITY.items()}
FALLBACK_US_DISPLAY = dict(_US_DISPLAY)
UNITS_SOURCE = "fallback"  # or "engine": where the tables in use come from


def _use_engine_units() -> None:
    """Replace the fallback tables by the engine's (units.h) where the engine has the unit."""
    global UNITS_SOURCE
    table = _engine.unit_table()  # quantity name -> (SI unit, {symbol: SI value of 1 symbol})
    for ours, theirs in _ENGINE_QUANTITY.items():
        if theirs in table:
            _UNITS_BY_QUANTITY[ours] = dict(table[theirs][1])
    for si, (label, factor) in list(_US_DISPLAY.items()):
        for si_unit, units in table.values():
            symbol = _ENGINE_SYMBOL.get(label, label)
            if si_unit.replace("*", " ") == si.replace("*", " ") and symbol in units:
                _US_DISPLAY[si] = (label, units[symbol])
    for study, names in (("response", "RESPONSE_OUTPUTS"), ("design", "DESIGN_OUTPUTS")):
        listed = tuple(o["name"] for o in _engine.outputs(study))
        globals()[names] = listed + tuple(n for n in globals()[names] if n not in listed)
    UNITS_SOURCE = "engine"


def parse_value(key: str, text) -> float:
    """SI value of a job-file value for parameter ``key`` ("100 ft", "2 Hz", 0.5): the engine's
    reader (params.h parse_parameter_value, bare numbers as SI) when the extension is built."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text)
    if _engine is not None and _engine.quantity_of(key) is not None:
        from .errors import JobError

        try:
            value = _engine.parse_value(key, str(text), True)
        except JobError as e:
            raise CubeError(str(e)) from None
        if isinstance(value, float):
            return value
        raise CubeError(f"{key}: {text!r} is not a number")
    m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*(.*?)\s*", str(text))
    if not m:
        raise CubeError(f"{key}: cannot read {text!r} as a number with a unit")
    number, unit = float(m.group(1)), m.group(2)
    if not unit:
        return number
    table = _UNITS_BY_QUANTITY.get(_QUANTITY_OF_KEY.get(key, ""), {})
    if unit not in table:
        raise CubeError(f"{key}: unit {unit!r} of {text!r} is not one the scripts know")
    return number * table[unit]


# --------------------------------------------------------------------------- the cube


class CubeError(Exception):
    """A cube that does not follow the layout, or a request it cannot answer."""


# Outputs the contract names (response and design studies), used to tell outputs from zip members.
RESPONSE_OUTPUTS = (
    "Ym", "Mtm", "Ym_span", "Mtm_span", "af", "bf", "ar", "br", "rms_front", "rms_rear",
    "freq_ratio", "peak_accel_front", "peak_accel_rear", "peak_accel_front_g",
    "peak_accel_rear_g", "force_variation", "Yof_max", "Yor_max",
)
DESIGN_OUTPUTS = (
    "EI", "I", "area", "height", "f1", "Vc", "ym", "deflection_ratio", "stress",
    "concrete_per_length", "limiting_frequency", "limiting_harmonic", "comfort_ratio",
    "iterations", "converged",
)
_BOOKKEEPING = ("status", "case_id", "error", "solver_used")
TRAILING_DIMS = ("harmonic", "span", "sample", "station", "support", "car")  # car: trains (per-car outputs)

if _engine is not None:
    _use_engine_units()


@dataclass
class Coordinate:
    name: str
    values: np.ndarray  # float64, or object array of str for text keys
    units: str = "1"
    text: bool = False

    def display(self, i: int, system: str = "si", digits: int = 4) -> str:
        """'100 ft', '2 Hz', '3', 'twin_i_beam'."""
        v = self.values[i]
        if self.text:
            return str(v)
        unit, factor = display_unit(self.units, system)
        return f"{format_number(v / factor, digits)}{(' ' + unit) if unit else ''}"


@dataclass
class Dim:
    name: str
    size: int
    coords: List[Coordinate]  # grid and trailing: one, named like the dim; zip/list: the members
    indexed: bool = False  # zip/list dims: the scale is 0..n-1

    def coordinate(self, name: Optional[str] = None) -> Coordinate:
        if name is None:
            return self.coords[0]
        for c in self.coords:
            if c.name == name:
                return c
        raise CubeError(f"dimension {self.name} has no coordinate {name}")

    def label(self, i: int, system: str = "si") -> str:
        return ", ".join(f"{c.name}={c.display(i, system)}" for c in self.coords)


@dataclass
class Variable:
    name: str
    data: np.ndarray
    dims: List[str]
    units: str = "1"
    long_name: str = ""


def _text(value) -> str:
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return _text(value[()])
    return str(value)


def _strings(array) -> np.ndarray:
    a = np.asarray(array, dtype=object)
    return np.vectorize(_text, otypes=[object])(a) if a.size else a


def _dim_names(ds: h5py.Dataset) -> List[Optional[str]]:
    """Names of the dimension scales attached to each axis of ``ds`` (None where none is)."""
    names: List[Optional[str]] = []
    for axis in range(ds.ndim):
        scales = ds.dims[axis]
        names.append(scales[0].name.rsplit("/", 1)[-1] if len(scales) else None)
    return names


def _parse_job(text) -> dict:
    if not text:
        return {}
    try:
        import yaml  # PyYAML, part of Debian's python3

        job = yaml.safe_load(_text(text))
        return job if isinstance(job, dict) else {}
    except Exception:  # a cube is still plottable without its job text
        return {}


def _job_order(members: List[str], job: dict) -> List[str]:
    """Members of a zip block in the job file's order (HDF5 lists datasets alphabetically)."""
    for block in (job.get("sweep") or []) if isinstance(job.get("sweep"), list) else []:
        for kind in ("zip", "list"):
            keys = list((block or {}).get(kind) or {}) if isinstance(block, dict) else []
            if keys and set(keys) == set(members):
                return keys
    return sorted(members)


def verify_seal(path: str) -> bool:
    """Checks the whole-file seal the engine writes into a cube's 512-byte HDF5 user block
    (docs/cube-format.md "Integrity"): "GUIDEWAY-CUBE 1", job, size and the SHA-256 of every byte
    after the block. Raises CubeError naming the file when it does not match; returns False for a
    file without a seal (written by an older engine), True when the seal checks."""
    import hashlib
    with open(path, "rb") as fh:
        block = fh.read(512)
        if not block.startswith(b"GUIDEWAY-CUBE 1\n"):
            return False
        fields = dict(line.split(" ", 1) for line in block.split(b"\0", 1)[0].decode("utf-8", "replace")
                      .splitlines()[1:] if " " in line)
        digest = hashlib.sha256()
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    if fields.get("size") != str(os.path.getsize(path)) or fields.get("sha256") != digest.hexdigest():
        raise CubeError(f"{path}: damaged file: its bytes do not match the SHA-256 sealed in it")
    return True


def format_number(v: float, digits: int = 4) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "nan"
    v = float(v)
    if v == int(v) and abs(v) < 1e6:
        return str(int(v))
    return f"{v:.{digits}g}"


@dataclass
class Cube:
    path: str
    attrs: Dict[str, object]
    dims: List[Dim]  # sweep dimensions, job order
    trailing: Dict[str, Dim]  # harmonic, span, sample where present
    outputs: Dict[str, Variable]
    histories: Dict[str, Variable]
    status: np.ndarray
    case_id: np.ndarray
    error: np.ndarray
    job: dict = field(default_factory=dict)
    solver_used: Optional[np.ndarray] = None
    overrides: Dict[str, float] = field(default_factory=dict)  # --set KEY=VALUE, SI

    # -- reading

    @classmethod
    def open(cls, path: str) -> "Cube":
        if not os.path.exists(path):
            raise CubeError(f"{path}: no such file")
        verify_seal(path)
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise CubeError(f"{path}: not an HDF5 file ({e})") from e
        with f:
            return cls._read(path, f)

    @classmethod
    def _read(cls, path: str, f: h5py.File) -> "Cube":
        if "status" not in f:
            raise CubeError(f"{path}: no /status dataset; is this a guideway cube?")
        attrs = {k: (_text(v) if isinstance(v, (bytes, str, np.bytes_)) else v) for k, v in f.attrs.items()}
        status_ds = f["status"]
        names = _dim_names(status_ds)
        if None in names:  # no dimension scales: fall back on the writer's list of names
            listed = re.split(r"[,\s]+", _text(attrs.get("guideway_dims", "")))
            listed = [n for n in listed if n]
            if len(listed) != status_ds.ndim:
                raise CubeError(f"{path}: /status has axes without dimension scales")
            names = listed

        job = _parse_job(attrs.get("job_yaml"))
        known_outputs = set(RESPONSE_OUTPUTS) | set(DESIGN_OUTPUTS)
        listed_outputs = [n for n in re.split(r"[,\s]+", _text(attrs.get("guideway_outputs", ""))) if n]
        known_outputs |= set(listed_outputs)

        def read_coord(name: str, ds: h5py.Dataset) -> Coordinate:
            if ds.dtype.kind in "OSU":
                return Coordinate(name, _strings(ds[()]), "", True)
            units = _text(ds.attrs.get("units", "1"))
            return Coordinate(name, np.asarray(ds[()], dtype=float), units, False)

        dims: List[Dim] = []
        for axis, name in enumerate(names):
            scale = f[name]
            size = status_ds.shape[axis]
            indexed = bool(re.fullmatch(r"(zip|list)\d+", name)) or "guideway_members" in scale.attrs
            if not indexed:
                dims.append(Dim(name, size, [read_coord(name, scale)]))
                continue
            members = [m for m in re.split(r"[,\s]+", _text(scale.attrs.get("guideway_members", ""))) if m]
            attached = lambda key: (key in f and isinstance(f[key], h5py.Dataset) and f[key].ndim == 1
                                    and _dim_names(f[key]) == [name])
            if not members:  # the job's zip block whose keys are attached to this scale
                for block in job.get("sweep") or [] if isinstance(job.get("sweep"), list) else []:
                    keys = [k for kind in ("zip", "list") for k in ((block or {}).get(kind) or {})] \
                        if isinstance(block, dict) else []
                    if keys and all(attached(k) for k in keys):
                        members = keys
                        break
            if not members:  # else every 1-D dataset attached to this scale that is not an output
                for key, ds in f.items():
                    if (isinstance(ds, h5py.Dataset) and ds.ndim == 1 and key != name
                            and key not in known_outputs and key not in _BOOKKEEPING
                            and _dim_names(ds) == [name]):
                        members.append(key)
                members = _job_order(members, job)
            coords = [read_coord(m, f[m]) for m in members] or [read_coord(name, scale)]
            dims.append(Dim(name, size, coords, True))

        trailing: Dict[str, Dim] = {}
        for tname in ("harmonic", "span", "station", "support", "car"):
            if tname in f and isinstance(f[tname], h5py.Dataset):
                trailing[tname] = Dim(tname, f[tname].shape[0], [read_coord(tname, f[tname])])
        hist_group = f.get("histories")
        if isinstance(hist_group, h5py.Group) and "sample" in hist_group:
            trailing["sample"] = Dim("sample", hist_group["sample"].shape[0],
                                     [read_coord("sample", hist_group["sample"])])

        sweep_names = [d.name for d in dims]
        coord_names = {c.name for d in dims for c in d.coords} | set(sweep_names)

        def read_variable(key: str, ds: h5py.Dataset) -> Variable:
            vdims = _dim_names(ds)
            n = len(sweep_names)
            if None in vdims or vdims[:n] != sweep_names:
                # Without scales, trust the layout: sweep dims then the named trailing dim.
                tail = _text(ds.attrs.get("guideway_trailing", ""))
                guess = sweep_names + ([tail] if tail else [])
                if ds.ndim == n + 1 and not tail:
                    guess = sweep_names + ["sample" if key in hist_names else "harmonic"]
                if len(guess) != ds.ndim:
                    raise CubeError(f"{path}: cannot tell the dimensions of /{key}")
                vdims = guess
            data = np.asarray(ds[()], dtype=float)
            if ds.dtype.kind in "iu" and "_FillValue" in ds.attrs:  # integer outputs: fill -> NaN
                data[np.asarray(ds[()]) == ds.attrs["_FillValue"]] = np.nan
            return Variable(key, data, list(vdims),
                            _text(ds.attrs.get("units", "1")), _text(ds.attrs.get("long_name", "")))

        hist_names = set(hist_group.keys()) if isinstance(hist_group, h5py.Group) else set()
        outputs: Dict[str, Variable] = {}
        for key, ds in f.items():
            if not isinstance(ds, h5py.Dataset) or key in _BOOKKEEPING or key in TRAILING_DIMS:
                continue
            if key in coord_names:
                continue  # a swept key (one HDF5 path cannot be both a coordinate and an output)
            if ds.dtype.kind not in "fiu" or ds.ndim == 0 or key == "status":
                continue  # text, and the fixed parameters' scalar coordinates
            outputs[key] = read_variable(key, ds)
        histories: Dict[str, Variable] = {}
        for key in sorted(hist_names):
            ds = hist_group[key]
            if key == "sample" or not isinstance(ds, h5py.Dataset):
                continue
            histories[key] = read_variable(key, ds)

        status = np.asarray(status_ds[()], dtype=np.uint8)
        case_id = _strings(f["case_id"][()]) if "case_id" in f else np.full(status.shape, "", object)
        error = _strings(f["error"][()]) if "error" in f else np.full(status.shape, "", object)
        solver_used = _strings(f["solver_used"][()]) if "solver_used" in f else None
        return cls(path, attrs, dims, trailing, outputs, histories, status, case_id, error, job, solver_used)

    # -- description

    @property
    def study(self) -> str:
        return _text(self.attrs.get("study", ""))

    @property
    def solver(self) -> str:
        return _text(self.attrs.get("solver", ""))

    @property
    def name(self) -> str:
        return _text(self.attrs.get("job_name", "")) or (self.job.get("name") if self.job else "") or \
            os.path.splitext(os.path.basename(self.path))[0]

    @property
    def shape(self) -> Tuple[int, ...]:
        return tuple(d.size for d in self.dims)

    def solver_of(self, index: Dict[str, int]) -> str:
        """Solver that ran the case (``/solver_used``), else the job's solver."""
        if self.solver_used is not None:
            v = self.solver_used[self.cell_tuple(index)] if self.solver_used.ndim else self.solver_used[()]
            if str(v):
                return str(v)
        return self.solver

    def counts(self) -> Dict[str, int]:
        return {"done": int(np.sum(self.status == 1)), "failed": int(np.sum(self.status == 2)),
                "pending": int(np.sum(self.status == 0))}

    def all_dims(self) -> Dict[str, Dim]:
        d = {x.name: x for x in self.dims}
        d.update(self.trailing)
        return d

    def dim(self, name: str) -> Dim:
        """The dimension called ``name``, or the zip dimension holding coordinate ``name``."""
        dims = self.all_dims()
        if name in dims:
            return dims[name]
        for d in self.dims:
            if any(c.name == name for c in d.coords):
                return d
        raise CubeError(
            f"{self.path}: no dimension or coordinate {name!r}; the cube has "
            + (", ".join(self.describe_dims()) or "no swept dimensions")
        )

    def coordinate(self, name: str) -> Coordinate:
        d = self.dim(name)
        return d.coordinate(name if any(c.name == name for c in d.coords) else None)

    def describe_dims(self) -> List[str]:
        out = []
        for d in self.dims:
            members = "" if not d.indexed else " (" + ", ".join(c.name for c in d.coords) + ")"
            out.append(f"{d.name}[{d.size}]{members}")
        return out

    def variable(self, name: str) -> Variable:
        if name in self.outputs:
            return self.outputs[name]
        if name in self.histories:
            return self.histories[name]
        raise CubeError(
            f"{self.path}: no output {name!r}; it has "
            + ", ".join(list(self.outputs) + [f"histories/{h}" for h in self.histories])
        )

    def fixed(self, key: str) -> Optional[float]:
        """SI value of a parameter held fixed in the job (None when the job does not fix it)."""
        fixed = (self.job or {}).get("fixed") or {}
        if key not in fixed:
            return None
        return parse_value(key, fixed[key])

    def parameter(self, key: str, index: Dict[str, int]) -> Optional[float]:
        """Value (SI) of parameter ``key`` in the case at ``index`` (--set, swept, or fixed)."""
        if key in self.overrides:
            return self.overrides[key]
        for d in self.dims:
            for c in d.coords:
                if c.name == key and not c.text:
                    return float(c.values[index.get(d.name, 0)])
        return self.fixed(key)

    def cells(self) -> Iterable[Dict[str, int]]:
        for idx in itertools.product(*[range(d.size) for d in self.dims]):
            yield dict(zip([d.name for d in self.dims], idx))

    def cell_tuple(self, index: Dict[str, int]) -> Tuple[int, ...]:
        return tuple(index.get(d.name, 0) for d in self.dims)

    # -- selecting

    def index_for(self, name: str, text: str) -> int:
        """Index along the dimension of ``name`` whose coordinate is nearest ``text``.

        ``text`` is a value in SI or with a unit ("100 ft"), a text value, or ``#i`` (0-based index).
        """
        d = self.dim(name)
        if text.startswith("#"):
            i = int(text[1:])
            if not 0 <= i < d.size:
                raise CubeError(f"{name}: index {i} outside 0..{d.size - 1}")
            return i
        c = self.coordinate(name)
        if c.text:
            hits = [i for i, v in enumerate(c.values) if v == text]
            if not hits:
                raise CubeError(f"{name}: no value {text!r}; values: {', '.join(map(str, c.values))}")
            return hits[0]
        value = parse_value(c.name, text)
        diffs = np.abs(c.values - value)
        i = int(np.argmin(diffs))
        tol = 1e-6 * max(1.0, abs(value))
        if diffs[i] > max(tol, 0.01 * np.ptp(c.values) if d.size > 1 else tol):
            raise CubeError(
                f"{name}: no value near {text}; values: "
                + ", ".join(format_number(v) for v in c.values) + (f" {c.units}" if c.units != "1" else "")
            )
        return i


def parse_selections(items: Sequence[str], cube: Cube) -> Dict[str, int]:
    """``["k=3", "span_length=100 ft"]`` -> {dimension name: index}."""
    out: Dict[str, int] = {}
    for item in items or []:
        if "=" not in item:
            raise CubeError(f"--select {item!r}: expected NAME=VALUE")
        name, value = item.split("=", 1)
        name = name.strip()
        out[cube.dim(name).name] = cube.index_for(name, value.strip())
    return out


def add_set_argument(parser) -> None:
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="supply a parameter the cube does not record, e.g. --set 'EI=9.66e12 lb*in^2' "
                             "(weight, span_length, EI, mass_per_length, fv, M, Omega, Vc)")


def apply_sets(cube: Cube, items: Sequence[str]) -> None:
    for item in items or []:
        if "=" not in item:
            raise CubeError(f"--set {item!r}: expected KEY=VALUE")
        key, value = (t.strip() for t in item.split("=", 1))
        cube.overrides[key] = parse_value(key, value)


# --------------------------------------------------------------------------- series


@dataclass
class Series:
    """One plotted curve: y against x at fixed indices of the other dimensions."""

    x: np.ndarray
    y: np.ndarray
    index: Dict[str, int]  # every dimension of the variable except x's -> index
    label: str = ""
    group: Dict[str, int] = field(default_factory=dict)  # the grouping dims' part of index
    extra: Dict[str, object] = field(default_factory=dict)

    def to_json(self) -> dict:
        d = {"label": self.label, "index": self.index, "x": _jsonable(self.x), "y": _jsonable(self.y)}
        d.update(self.extra)
        return d


def _jsonable(a) -> list:
    return [None if (v is None or not np.isfinite(v)) else float(v) for v in np.asarray(a, float).ravel()]


def extract_series(cube: Cube, var_name: str, x_name: str, select: Dict[str, int],
                   groups: Optional[List[str]] = None, system: str = "si") -> Tuple[List[Series], List[str]]:
    """Curves of ``var_name`` against ``x_name``.

    Every other dimension of the variable is fixed by ``select``, is of size 1, or becomes a
    grouping dimension (one curve per combination of its values). ``groups`` orders the grouping
    dimensions; the rest follow in the variable's order. Returns the curves and the grouping dims.
    """
    var = cube.variable(var_name)
    xdim = cube.dim(x_name)
    if xdim.name not in var.dims:
        raise CubeError(f"{var_name} does not vary along {x_name} (its dimensions: {', '.join(var.dims)})")
    xcoord = xdim.coordinate(x_name if any(c.name == x_name for c in xdim.coords) else None)
    if xcoord.text:
        raise CubeError(f"{x_name} holds text values and cannot be an x axis")
    dims = cube.all_dims()
    for name in select:
        if name not in var.dims:
            raise CubeError(f"--select {name}: {var_name} has no such dimension ({', '.join(var.dims)})")
    others = [d for d in var.dims if d != xdim.name and d not in select]
    wanted = [cube.dim(g).name for g in (groups or [])]
    for g in wanted:
        if g not in others:
            raise CubeError(f"cannot group by {g}: it is the x axis, selected, or not a dimension of {var_name}")
    group_dims = wanted + [d for d in others if d not in wanted and dims[d].size > 1]
    fixed = {d: 0 for d in others if d not in group_dims}
    fixed.update(select)
    series = []
    for combo in itertools.product(*[range(dims[g].size) for g in group_dims]):
        index = dict(fixed)
        index.update(zip(group_dims, combo))
        slicer = tuple(slice(None) if d == xdim.name else index[d] for d in var.dims)
        y = np.asarray(var.data[slicer], dtype=float)
        label = ", ".join(dims[g].label(i, system) for g, i in zip(group_dims, combo))
        series.append(Series(np.asarray(xcoord.values, float).copy(), y, index, label,
                             dict(zip(group_dims, combo))))
    return series, group_dims


# --------------------------------------------------------------------------- writing


def script_parser(prog: str, doc: str, description: Optional[str] = None):
    """A script's argument parser: the first paragraph of its docstring `doc` as the description
    (unless `description` is given), the rest as the epilog, laid out as written."""
    import argparse

    return argparse.ArgumentParser(
        prog=prog,
        description=doc.split("\n\n")[0] if description is None else description,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=doc.split("\n\n", 1)[1],
    )


def add_common_arguments(parser) -> None:
    parser.add_argument("-o", "--out", required=True, help="PNG file to write")
    parser.add_argument("--svg", action="store_true", help="also write an SVG next to the PNG")
    parser.add_argument("--data-out", metavar="FILE.json",
                        help="also write the plotted series (x, y and the cube index of every curve) as JSON")
    parser.add_argument("--title", help="figure title (default: from the cube)")
    parser.add_argument("--dpi", type=int, default=120, help="PNG resolution (default 120)")


def save_figure(fig, out: str, svg: bool = False, dpi: int = 120) -> List[str]:
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    written = [out]
    fig.savefig(out, dpi=dpi, metadata={"Software": None} if out.endswith(".png") else None)
    if svg:
        svg_path = os.path.splitext(out)[0] + ".svg"
        fig.savefig(svg_path, metadata={"Date": None})
        written.append(svg_path)
    return written


def write_data(path: Optional[str], payload: dict) -> None:
    if not path:
        return
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(payload, fh, indent=1, allow_nan=False)
        fh.write("\n")


def use_agg():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def run_main(main: Callable[[Optional[Sequence[str]]], int], argv=None) -> int:
    """Runs a script's main, turning CubeError into a one-line message and exit code 2."""
    import sys

    try:
        return main(argv)
    except CubeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


def _has_finite_data(ax) -> bool:
    import numpy as np

    for line in ax.lines:
        if getattr(line, "_guideway_reference", False):
            continue
        x, y = (np.asarray(a, dtype=float) for a in line.get_data())
        if x.size and y.size and (np.isfinite(x) & np.isfinite(y)).any():
            return True
    for coll in ax.collections:
        offsets = np.asarray(coll.get_offsets(), dtype=float)
        if offsets.size and np.isfinite(offsets).all(axis=-1).any():
            return True
        if any(np.isfinite(np.asarray(p.vertices, dtype=float)).all(axis=-1).any() for p in coll.get_paths()):
            return True
    return bool(ax.patches or ax.images)


def check_every_panel_drawn(fig) -> None:
    """A figure with an empty panel is an error, not a picture (issue 11.8): every data axes
    (colour bars aside) must hold at least one finite point; reference lines drawn with
    reference_line() do not count. A script may say why a panel is empty by setting
    ax._guideway_empty_reason."""
    for ax in fig.axes:
        if hasattr(ax, "_colorbar") or ax.get_label() == "<colorbar>" or not ax.get_visible():
            continue
        if not _has_finite_data(ax):
            what = ax.get_title() or ax.get_ylabel() or "a panel"
            raise CubeError(getattr(ax, "_guideway_empty_reason", None)
                            or f"nothing to draw in the panel {what!r}: the cube has no finite values for it")


def reference_line(ax, *args, **kwargs):
    """A horizontal reference line that does not count as data for check_every_panel_drawn."""
    line = ax.axhline(*args, **kwargs)
    line._guideway_reference = True
    return line


def figure_main(make_parser, build, argv=None) -> int:
    """The main of every plotting script: parse the arguments, build the figure and its plotted
    data, save the figure (PNG, and SVG with --svg), write the data (--data-out)."""

    def main(args_list: Optional[Sequence[str]]) -> int:
        args = make_parser().parse_args(args_list)
        fig, payload = build(args)
        check_every_panel_drawn(fig)
        for path in save_figure(fig, args.out, args.svg, args.dpi):
            print(path)
        write_data(args.data_out, payload)
        return 0

    return run_main(main, argv)


# --------------------------------------------------------------------------- scales of a case


def first_frequency(cube: Cube, index: Dict[str, int]) -> Optional[float]:
    """f* [Hz] of the case's span (seed eq. 2.3) when the cube gives EI, mass_per_length, span_length."""
    ei, rho_a, ls = (cube.parameter(k, index) for k in ("EI", "mass_per_length", "span_length"))
    if None in (ei, rho_a, ls):
        return None
    return math.pi / (2.0 * ls * ls) * math.sqrt(ei / rho_a)


def vehicle_frequency(cube: Cube, index: Dict[str, int]) -> Optional[float]:
    """f_v [Hz] of the case: the parameter fv, or f* / Omega."""
    fv = cube.parameter("fv", index)
    if fv is not None:
        return fv
    omega, fstar = cube.parameter("Omega", index), first_frequency(cube, index)
    if omega is not None and fstar is not None:
        return fstar / omega
    return None


def acceleration_to_g(cube: Cube, index: Dict[str, int]) -> Optional[float]:
    """Factor from the engine's acceleration unit omega_v^2 y* to g for the case, or None.

    Dimensional cases: omega_v^2 y* / g with y* = 2 W l_s^3 / (pi^4 EI) (seed Table 2.1).
    Nondimensional ones: omega*^2 y* / g = 2 M, so omega_v^2 y* / g = 2 M / Omega^2 (physics.md 5).
    """
    w, ls, ei = (cube.parameter(k, index) for k in ("weight", "span_length", "EI"))
    fv = vehicle_frequency(cube, index)
    if None not in (w, ls, ei, fv):
        ystar = 2.0 * w * ls**3 / (math.pi**4 * ei)
        return (2.0 * math.pi * fv) ** 2 * ystar / STANDARD_GRAVITY
    m, omega = cube.parameter("M", index), cube.parameter("Omega", index)
    if m is None and None not in (w, ls) and cube.parameter("mass_per_length", index) is not None:
        m = w / (STANDARD_GRAVITY * cube.parameter("mass_per_length", index) * ls)
    if omega is None and fv is not None and first_frequency(cube, index) is not None:
        omega = first_frequency(cube, index) / fv
    if m is not None and omega is not None:
        return 2.0 * m / omega**2
    return None


# --------------------------------------------------------------------------- xarray


def open_dataset(path, **kwargs):
    """The cube as an ``xarray.Dataset`` (``engine="h5netcdf"``, the layout is netCDF-4): the
    seal is verified first (a damaged cube is a CubeError, never data); every output keeps its
    ``units`` and ``long_name`` attributes (filled from the engine's catalogue when a writer left
    them out), and the swept parameters are coordinates. ``kwargs`` go to xarray.open_dataset
    (``group="histories"`` for the time histories)."""
    import xarray as xr

    path = os.fspath(path)
    if not os.path.exists(path):
        raise CubeError(f"{path}: no such file")
    verify_seal(path)
    kwargs.setdefault("engine", "h5netcdf")
    ds = xr.open_dataset(path, **kwargs)
    if _engine is not None and kwargs.get("group") is None:
        study = _text(ds.attrs.get("study", "response"))
        for o in _engine.outputs(study if study in ("response", "design") else "response"):
            if o["name"] in ds.variables:
                attrs = ds[o["name"]].attrs
                attrs.setdefault("units", o["units"])
                attrs.setdefault("long_name", o["long_name"])
    return ds
