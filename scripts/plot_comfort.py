#!/usr/bin/python3
"""Ride comfort from a guideway cube, like the report's Figs. 4.1 and 4.4.

For each case (one per value of --speeds, by default the swept `speed`), the rms body
acceleration of every harmonic of the periodic guideway excitation, at the front and/or rear
suspension attachment point, is drawn in g against the harmonic's frequency in Hz, over the
permissible rms acceleration of a comfort specification (seed Fig. 4.1; the built-in
`dot-tlv-1975` is a reconstruction of that figure, see guideway_cube.COMFORT_SPECS).

Conversions, per case (seed Table 2.1, physics.md section 6):
  frequency of harmonic i   f_i = freq_ratio_i * f_v
  rms in g                  rms_i * omega_v^2 y* / g,  y* = 2 W l_s^3 / (pi^4 EI), omega_v = 2 pi f_v
                            (nondimensional jobs: rms_i * 2 M / Omega^2)
so the cube must give f_v (fv, or Omega with EI, mass_per_length, span_length) and either weight,
span_length and EI, or M and Omega, swept or fixed in the job.

Example (the guideway of the report's Table 4.4 at 90-150 mph):
  /usr/bin/python3 scripts/plot_comfort.py results/fig4-4.h5 --speeds speed -o fig4-4.png
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402

ENDS = {"front": ("rms_front", "o", "-"), "rear": ("rms_rear", "s", "--")}
MAX_LEGEND_CASES = 8  # more cases: a colormap and a colour bar instead of one legend entry each


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("plot_comfort.py", __doc__)
    p.add_argument("cube", help="response cube with rms_front, rms_rear and freq_ratio")
    p.add_argument("--speeds", help="dimension giving one set of points per value (default speed, else Vc)")
    p.add_argument("--select", action="append", default=[], metavar="NAME=VALUE",
                   help="hold another swept dimension at one value")
    p.add_argument("--end", choices=["front", "rear", "both"], default="both",
                   help="attachment point(s) to draw (default both)")
    p.add_argument("--comfort", help="comfort specification (default: the job's `comfort`, else dot-tlv-1975; "
                                     f"built in: {', '.join(gc.COMFORT_SPECS)})")
    p.add_argument("--comfort-scale", type=float,
                   help="multiplies the permissible levels (default: the job's comfort_scale, else 1)")
    p.add_argument("--units", choices=["si", "us"], default="us", help="units of the speed labels (default us)")
    gc.add_set_argument(p)
    gc.add_common_arguments(p)
    return p


def comfort_choice(args, cube: gc.Cube):
    fixed = (cube.job or {}).get("fixed") or {}
    name = args.comfort or (fixed.get("comfort") if isinstance(fixed.get("comfort"), str) else None) or "dot-tlv-1975"
    if name not in gc.COMFORT_SPECS:
        raise gc.CubeError(f"comfort specification {name!r} is not built into the scripts "
                           f"({', '.join(gc.COMFORT_SPECS)}); pass --comfort")
    scale = args.comfort_scale if args.comfort_scale is not None else float(fixed.get("comfort_scale", 1.0))
    return name, scale


def build(args, cube: Optional[gc.Cube] = None):
    plt = gc.use_agg()
    cube = cube or gc.Cube.open(args.cube)
    gc.apply_sets(cube, args.set)
    for needed in ("rms_front", "rms_rear", "freq_ratio"):
        cube.variable(needed)
    speeds = args.speeds
    if speeds is None:
        names = {c.name for d in cube.dims for c in d.coords}
        speeds = "speed" if "speed" in names else ("Vc" if "Vc" in names else None)
    groups = [speeds] if speeds else []
    select = gc.parse_selections(args.select, cube)
    ends = ["front", "rear"] if args.end == "both" else [args.end]
    name, scale = comfort_choice(args, cube)

    freq_series, _ = gc.extract_series(cube, "freq_ratio", "harmonic", select, groups, args.units)
    # Up to MAX_LEGEND_CASES cases get a colour each in the legend; more share one colormap with a
    # colour bar along the grouping dimension, so no colour repeats and the legend stays short.
    many = len(freq_series) > MAX_LEGEND_CASES
    cmap = plt.get_cmap("viridis")
    colour = [cmap(j / max(1, len(freq_series) - 1)) if many else f"C{j}" for j in range(len(freq_series))]
    fig, ax = plt.subplots(figsize=(9.6, 5.0), layout="constrained")
    drawn = []
    for j, fs in enumerate(freq_series):
        case = {d: i for d, i in fs.index.items() if d != "harmonic"}
        fv = gc.vehicle_frequency(cube, case)
        to_g = gc.acceleration_to_g(cube, case)
        if fv is None or to_g is None:
            raise gc.CubeError(
                f"{cube.path}: cannot convert to Hz and g for case {fs.label or case}: the job must give fv "
                "and weight, span_length, EI (or M and Omega)")
        f_hz = fs.y * fv
        for end in ends:
            var, marker, _ = ENDS[end]
            rms, _ = gc.extract_series(cube, var, "harmonic", dict(case), [], args.units)
            y = rms[0].y * to_g
            label = f"{fs.label or cube.name}, {end}"
            # Harmonics are separate frequencies, not a curve: markers, no line across them.
            ax.plot(f_hz, y, marker=marker, ls="none", ms=5, color=colour[j],
                    mfc="none" if end == "rear" else colour[j], label=label)
            drawn.append(gc.Series(f_hz, y, case, label, extra={
                "end": end, "output": var, "harmonic": [int(h) for h in rms[0].x],
                "fv_hz": fv, "accel_to_g": to_g}))
    if not any(np.isfinite(s.x).any() and np.isfinite(s.y).any() for s in drawn):
        raise gc.CubeError(f"{cube.path}: no finished case with finite rms accelerations to draw "
                           "(failed or pending cases, or a job without a vehicle)")
    finite = np.concatenate([s.x[np.isfinite(s.x) & (s.x > 0)] for s in drawn] or [np.array([1.0])])
    f_lo = min(1.0, finite.min() / 1.5) if finite.size else 1.0
    f_hi = max(20.0, finite.max() * 1.5) if finite.size else 20.0
    fc = np.geomspace(f_lo, f_hi, 200)
    limit = gc.comfort_limit(fc, name, scale)
    curve_label = f"{name} (reconstructed Fig. 4.1)" if name == "dot-tlv-1975" else name
    curve_label += f" x {scale:g}" if scale != 1 else ""
    ax.plot(fc, limit, color="k", lw=2.0, label=curve_label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("frequency of the harmonic [Hz]")
    ax.set_ylabel("rms body acceleration [g]")
    ax.grid(True, which="both", alpha=0.25)
    # Legend: one entry per case (colour) unless a colour bar stands for them, one per attachment
    # point (marker), the comfort curve; outside the axes, kept in the figure by the layout.
    from matplotlib.lines import Line2D

    handles = [] if many else [Line2D([], [], color=colour[j], marker="o", ls="none", label=fs.label or cube.name)
                               for j, fs in enumerate(freq_series)]
    handles += [Line2D([], [], color="0.3", marker=ENDS[e][1], ls="none",
                       mfc="none" if e == "rear" else "0.3", label=f"{e} attachment point") for e in ends]
    handles.append(Line2D([], [], color="k", lw=2.0, label=curve_label))
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    if many:
        import matplotlib as mpl

        dim = cube.all_dims()[speeds] if speeds else None
        ends_label = ((dim.label(0, args.units), dim.label(dim.size - 1, args.units)) if dim is not None
                      else ("first case", "last case"))
        sm = mpl.cm.ScalarMappable(cmap=cmap, norm=mpl.colors.Normalize(0, len(freq_series) - 1))
        bar = fig.colorbar(sm, ax=ax, location="bottom", pad=0.01, shrink=0.5, aspect=40)
        bar.set_ticks([0, len(freq_series) - 1])
        bar.set_ticklabels(list(ends_label))
        bar.ax.tick_params(labelsize=7)
        bar.set_label(f"{len(freq_series)} cases along {speeds}", fontsize=7)
    held = ", ".join(cube.all_dims()[d].label(i, args.units) for d, i in select.items())
    ax.set_title(args.title or f"{cube.name}: rms acceleration per harmonic" + (f" ({held})" if held else ""),
                 fontsize=10)
    payload = {
        "script": "plot_comfort",
        "cube": os.path.abspath(cube.path),
        "comfort": {"name": name, "scale": scale, "f_hz": gc._jsonable(fc), "limit_g": gc._jsonable(limit)},
        "x": {"name": "frequency", "units": "Hz"},
        "y": {"name": "rms acceleration", "units": "g"},
        "series": [s.to_json() for s in drawn],
    }
    return fig, payload


def main(argv: Optional[Sequence[str]] = None) -> int:
    return gc.figure_main(parser, build, argv)


if __name__ == "__main__":
    sys.exit(main())
