#!/usr/bin/python3
"""Response curves from a guideway cube, like the report's Figs. 3.1-3.11.

One output (Ym, Mtm, Ym_span, rms_front, ...) against one swept parameter (by default Vc), one
curve per value of every other swept dimension (or of the ones named with --curves); dimensions
fixed with --select are held at one value. When the x axis is the crossing frequency ratio Vc the
quasi-static region (Vc < 0.5, seed section 3.2) is shaded and the first-mode resonance (Vc = 2:
the span crossing time equals half a period of free vibration) is marked.

Example:
  /usr/bin/python3 scripts/plot_response.py results/fig3-1.h5 --y Ym --x Vc --curves k -o fig.png
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402

QUASI_STATIC_VC = 0.5  # seed 3.2: Ym ~ static value for Vc < 0.5 (point force)
RESONANCE_VC = 2.0  # seed 3.2: first-mode resonance of the span crossing


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("plot_response.py", __doc__, description=__doc__.split("\n\n")[0] + " Reads any response (or design) cube.")
    p.add_argument("cube", help="result cube (.h5) written by `guideway run`")
    p.add_argument("--y", default="Ym", help="output to plot (default Ym)")
    p.add_argument("--x", help="swept parameter on the x axis (default Vc, else the first swept dimension)")
    p.add_argument("--curves", default="",
                   help="comma-separated dimensions that give one curve per value (default: every "
                        "other dimension with more than one value)")
    p.add_argument("--select", action="append", default=[], metavar="NAME=VALUE",
                   help="hold a dimension at one value: k=3, span_length=100 ft, harmonic=3, zip1=#0")
    p.add_argument("--units", choices=["si", "us"], default="si", help="units of labels and axes")
    p.add_argument("--logx", action="store_true")
    p.add_argument("--logy", action="store_true")
    p.add_argument("--no-regions", action="store_true", help="do not shade quasi-static / resonance regions")
    gc.add_common_arguments(p)
    return p


def default_x(cube: gc.Cube, var: gc.Variable) -> str:
    sweep = [d for d in cube.dims if d.name in var.dims]
    for d in sweep:
        if any(c.name == "Vc" for c in d.coords) and d.size > 1:
            return "Vc"
    for d in sweep:
        if d.size > 1 and not d.coordinate().text:
            return d.coordinate().name
    raise gc.CubeError(f"{cube.path}: no swept numeric dimension to put on the x axis")


def build(args, cube: Optional[gc.Cube] = None):
    """Returns (figure, payload); payload is what --data-out writes."""
    plt = gc.use_agg()
    cube = cube or gc.Cube.open(args.cube)
    var = cube.variable(args.y)
    x_name = args.x or default_x(cube, var)
    select = gc.parse_selections(args.select, cube)
    groups = [g.strip() for g in args.curves.split(",") if g.strip()]
    series, group_dims = gc.extract_series(cube, args.y, x_name, select, groups, args.units)
    xcoord = cube.coordinate(x_name)
    xunit, xfactor = gc.display_unit(xcoord.units, args.units)
    yunit, yfactor = gc.display_unit(var.units, args.units)

    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    for s in series:
        s.x = s.x / xfactor
        s.y = s.y / yfactor
        ax.plot(s.x, s.y, marker="." if len(s.x) < 40 else None, label=s.label or args.y)
    if args.logx:
        ax.set_xscale("log")
    if args.logy:
        ax.set_yscale("log")
    if x_name == "Vc" and not args.no_regions:
        lo, hi = ax.get_xlim()
        if lo < QUASI_STATIC_VC:
            ax.axvspan(max(lo, 0.0), QUASI_STATIC_VC, color="0.9", zorder=0, label="quasi-static (Vc < 0.5)")
        if lo < RESONANCE_VC < hi:
            ax.axvline(RESONANCE_VC, color="0.4", ls=":", lw=1.2, zorder=0,
                       label="first-mode resonance (Vc = 2)")._guideway_reference = True
        ax.set_xlim(lo, hi)
    ax.set_xlabel(f"{x_name}" + (f" [{xunit}]" if xunit else ""))
    ax.set_ylabel(f"{args.y}" + (f" [{yunit}]" if yunit else "") + (f"\n{var.long_name}" if var.long_name not in ("", args.y) else ""),
                  fontsize=9)
    ax.grid(True, alpha=0.3)
    if len(series) > 1 or x_name == "Vc":
        ax.legend(fontsize=8, loc="best")
    held = ", ".join(cube.all_dims()[d].label(i, args.units) for d, i in select.items())
    ax.set_title(args.title or f"{cube.name}: {args.y} against {x_name}" + (f" ({held})" if held else ""),
                 fontsize=10)
    fig.tight_layout()
    payload = {
        "script": "plot_response",
        "cube": os.path.abspath(cube.path),
        "output": args.y,
        "x": {"name": x_name, "dim": cube.dim(x_name).name, "units": xunit, "si_factor": xfactor},
        "y": {"name": args.y, "units": yunit, "si_factor": yfactor},
        "curve_dims": group_dims,
        "series": [s.to_json() for s in series],
    }
    return fig, payload


def main(argv: Optional[Sequence[str]] = None) -> int:
    return gc.figure_main(parser, build, argv)


if __name__ == "__main__":
    sys.exit(main())
