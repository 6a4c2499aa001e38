#!/usr/bin/python3
"""Design material from a design cube, like the report's Figs. 5.1-5.2.

Span material per guideway length (the design output concrete_per_length; cubic yards per mile
with --units us, the report's unit, or m^3/m) against span length, one panel per value of
--panels (default the vehicle weight), one curve per combination of the other swept dimensions
(number of spans k, suspension frequency fv, ...): colour follows the first curve dimension and
line style the second. Failed or unconverged designs are gaps, and are listed on the figure.

Example:
  /usr/bin/python3 scripts/plot_material.py results/tables-150mph.h5 -o fig5-1.png
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402

STYLES = ["-", "--", ":", "-."]
MARKERS = ["o", "s", "^", "D", "v", "P"]


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("plot_material.py", __doc__)
    p.add_argument("cube", help="design cube (study: design)")
    p.add_argument("--y", default="concrete_per_length", help="design output (default concrete_per_length)")
    p.add_argument("--x", default="span_length", help="swept parameter on the x axis (default span_length)")
    p.add_argument("--panels", help="dimension giving one panel per value (default weight when swept; 'none' for one)")
    p.add_argument("--curves", default="",
                   help="comma-separated dimensions giving curves, colour first then style (default k, fv, ...)")
    p.add_argument("--select", action="append", default=[], metavar="NAME=VALUE",
                   help="hold a dimension at one value (speed=150 mph)")
    p.add_argument("--units", choices=["si", "us"], default="us", help="units (default us, as the report)")
    gc.add_common_arguments(p)
    return p


def build(args, cube: Optional[gc.Cube] = None):
    plt = gc.use_agg()
    cube = cube or gc.Cube.open(args.cube)
    if cube.study and cube.study != "design":
        raise gc.CubeError(f"{cube.path}: a {cube.study} cube; plot_material.py reads design cubes")
    var = cube.variable(args.y)
    select = gc.parse_selections(args.select, cube)
    xdim = cube.dim(args.x).name
    coord_names = {c.name: d.name for d in cube.dims for c in d.coords}
    panel_dim = None
    if args.panels and args.panels != "none":
        panel_dim = cube.dim(args.panels).name
    elif args.panels is None and "weight" in coord_names and coord_names["weight"] != xdim \
            and coord_names["weight"] not in select and cube.dim("weight").size > 1:
        panel_dim = coord_names["weight"]
    curve_req = [g.strip() for g in args.curves.split(",") if g.strip()]
    if not curve_req:
        curve_req = [n for n in ("k", "fv") if n in coord_names and coord_names[n] not in (xdim, panel_dim)
                     and coord_names[n] not in select]
    groups = ([panel_dim] if panel_dim else []) + curve_req
    series, group_dims = gc.extract_series(cube, args.y, args.x, select, groups, args.units)
    curve_dims = [g for g in group_dims if g != panel_dim]
    dims = cube.all_dims()
    npan = dims[panel_dim].size if panel_dim else 1
    xcoord = cube.coordinate(args.x)
    xunit, xfactor = gc.display_unit(xcoord.units, args.units)
    yunit, yfactor = gc.display_unit(var.units, args.units)

    fig, axes = plt.subplots(1, npan, figsize=(4.0 * npan + 1.2, 4.4), squeeze=False, sharey=True)
    for s in series:
        s.x = s.x / xfactor
        s.y = s.y / yfactor
        col = s.group.get(panel_dim, 0) if panel_dim else 0
        ax = axes[0][col]
        c = s.group.get(curve_dims[0], 0) if curve_dims else 0
        st = s.group.get(curve_dims[1], 0) if len(curve_dims) > 1 else 0
        label = ", ".join(dims[g].label(s.group[g], args.units) for g in curve_dims) or args.y
        s.label = label
        s.extra["panel"] = col
        ax.plot(s.x, s.y, color=f"C{c % 10}", ls=STYLES[st % len(STYLES)], marker=MARKERS[c % len(MARKERS)],
                ms=4, label=label)
    for col in range(npan):
        ax = axes[0][col]
        ax.grid(True, alpha=0.3)
        ax.set_xlabel(f"{args.x}" + (f" [{xunit}]" if xunit else ""))
        if panel_dim:
            ax.set_title(dims[panel_dim].label(col, args.units), fontsize=9)
        ax.legend(fontsize=7, loc="best")
    ylabel = "concrete per guideway length" if args.y == "concrete_per_length" else args.y
    axes[0][0].set_ylabel(ylabel + (f" [{yunit}]" if yunit else ""))
    failed = int(np.sum(cube.status == 2))
    held = ", ".join(dims[d].label(i, args.units) for d, i in select.items())
    title = args.title or f"{cube.name}: span material" + (f" ({held})" if held else "")
    if failed:
        title += f" — {failed} failed design(s) not drawn"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    payload = {
        "script": "plot_material",
        "cube": os.path.abspath(cube.path),
        "output": args.y,
        "x": {"name": args.x, "dim": xdim, "units": xunit, "si_factor": xfactor},
        "y": {"name": args.y, "units": yunit, "si_factor": yfactor},
        "panel_dim": panel_dim,
        "curve_dims": curve_dims,
        "series": [s.to_json() for s in series],
    }
    return fig, payload


def main(argv: Optional[Sequence[str]] = None) -> int:
    return gc.figure_main(parser, build, argv)


if __name__ == "__main__":
    sys.exit(main())
