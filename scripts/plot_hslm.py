#!/usr/bin/python3
"""Maximum deck acceleration against speed, one curve per train, with the EN 1990 A2 limit.

The figure of every high-speed railway bridge check (EN 1991-2 6.4.6, EN 1990 A2.4.4.2.1): for a
response cube swept over `train` (HSLM-A1 ... A10, or any train values) and `speed`, the output
deck_accel_max [m/s^2] (or --value, e.g. deflection_max) against the speed in km/h (--units us:
mph), one curve per train, and a horizontal line at the deck-acceleration limit: the job's
deck_accel_limit (3.5 m/s^2 ballasted, 5 m/s^2 direct fastening), else 3.5 m/s^2, or --limit.
Other swept dimensions are held with --select NAME=VALUE, or give one curve per combination.

Example (the HSLM envelope of a 20 m prestressed deck, docs/trains.md):
  /usr/bin/python3 scripts/plot_hslm.py results/hslm-20m-prestressed.h5 -o hslm.png
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from typing import Optional, Sequence

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402

# EN 1990 A2.4.4.2.1 (physics.md section 9), m/s^2.
LIMITS = {"ballasted": 3.5, "direct": 5.0}
MAX_LEGEND = 12


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("plot_hslm.py", __doc__)
    p.add_argument("cube", help="response cube swept over train and speed")
    p.add_argument("--value", default="deck_accel_max",
                   help="output to draw (default deck_accel_max; deflection_max, phi_dyn, ...)")
    p.add_argument("--limit", help="limit line: ballasted (3.5 m/s^2), direct (5 m/s^2), a number in "
                                   "m/s^2, or none (default: the job's deck_accel_limit, else 3.5)")
    p.add_argument("--select", action="append", default=[], metavar="NAME=VALUE",
                   help="hold another swept dimension at one value")
    p.add_argument("--units", choices=["si", "us"], default="si",
                   help="speed axis in km/h (si, default) or mph (us)")
    gc.add_set_argument(p)
    gc.add_common_arguments(p)
    return p


def train_label(text: str) -> str:
    """A train coordinate as a short label: the built-in name, a train file's name, HSLM-B(N,d)."""
    if not text.startswith("{"):
        return text
    try:
        v = json.loads(text)
    except ValueError:
        return text
    if "hslm-b" in v:
        b = v["hslm-b"]
        return f"HSLM-B(N={b['N']:g},d={b['d']:g})"
    return str(v.get("name", text))


def limit_of(args, cube: gc.Cube) -> Optional[float]:
    """The limit line in m/s^2, or None for --limit none."""
    text = args.limit
    if text is None:
        fixed = (cube.job or {}).get("fixed") or {}
        text = fixed.get("deck_accel_limit", "ballasted")
    text = str(text).strip()
    if text == "none":
        return None
    if text in LIMITS:
        return LIMITS[text]
    m = re.fullmatch(r"([-+0-9.eE]+)\s*(m/s\^2|m/s2)?", text)
    if m:
        return float(m.group(1))
    try:
        return gc.parse_value("deck_accel_limit", text)
    except Exception as e:  # noqa: BLE001 - any unreadable text is the user's --limit
        raise gc.CubeError(f"--limit {text!r}: expected ballasted, direct, none or an acceleration "
                           f"in m/s^2 ({e})")


def build(args, cube: Optional[gc.Cube] = None):
    plt = gc.use_agg()
    cube = cube or gc.Cube.open(args.cube)
    gc.apply_sets(cube, args.set)
    var = cube.variable(args.value)
    names = {c.name for d in cube.dims for c in d.coords}
    if "speed" not in names:
        raise gc.CubeError(f"{cube.path}: the cube is not swept over speed")
    groups = ["train"] if "train" in names else []
    select = gc.parse_selections(args.select, cube)
    series, group_dims = gc.extract_series(cube, args.value, "speed", select, groups, args.units)
    to_speed = 3.6 if args.units == "si" else 1 / 0.44704
    speed_unit = "km/h" if args.units == "si" else "mph"
    train_coord = cube.coordinate("train") if "train" in names else None
    fig, ax = plt.subplots(figsize=(9.6, 5.4), layout="constrained")
    cmap = plt.get_cmap("tab10" if len(series) <= 10 else "viridis")
    drawn = []
    for j, s in enumerate(series):
        parts = []
        for g in group_dims:
            dim = cube.all_dims()[g]
            if train_coord is not None and any(c.name == "train" for c in dim.coords):
                parts.append(train_label(str(train_coord.values[s.index[g]])))
            else:
                parts.append(dim.label(s.index[g], args.units))
        label = ", ".join(parts) or cube.name
        x = s.x * to_speed
        colour = cmap(j % 10) if len(series) <= 10 else cmap(j / max(1, len(series) - 1))
        ax.plot(x, s.y, marker=".", ms=3, lw=1.2, color=colour, label=label)
        drawn.append(gc.Series(x, s.y, s.index, label))
    if not any(np.isfinite(s.y).any() for s in drawn):
        raise gc.CubeError(f"{cube.path}: no finished case with a finite {args.value} to draw")
    limit = limit_of(args, cube) if args.value == "deck_accel_max" else None
    if limit is not None:
        line = ax.axhline(limit, color="k", lw=2.0, ls="--",
                          label=f"EN 1990 A2.4.4.2.1 limit {limit:g} m/s$^2$")
        line._guideway_reference = True
    ax.set_xlabel(f"speed ({speed_unit})")
    unit = var.units if var.units not in ("", "1") else ""
    ax.set_ylabel(args.value.replace("_", " ") + (f" ({unit})" if unit else ""))
    ax.set_ylim(bottom=0)
    ax.grid(True, lw=0.3)
    if len(series) <= MAX_LEGEND:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    held = ", ".join(cube.all_dims()[d].label(i, args.units) for d, i in select.items())
    ax.set_title(args.title or f"{cube.name}: {args.value} against speed" + (f" ({held})" if held else ""),
                 fontsize=10)
    payload = {
        "script": "plot_hslm",
        "cube": os.path.abspath(cube.path),
        "limit": limit,
        "x": {"name": "speed", "units": speed_unit},
        "y": {"name": args.value, "units": var.units},
        "series": [s.to_json() for s in drawn],
    }
    return fig, payload


def main(argv: Optional[Sequence[str]] = None) -> int:
    return gc.figure_main(parser, build, argv)


if __name__ == "__main__":
    sys.exit(main())
