#!/usr/bin/python3
"""Time histories from a guideway cube, like the report's Figs. 3.12-3.19.

Needs a cube of a job with `outputs: [histories, ...]`. Panels, one row per --kind and one column
per case (every swept dimension not fixed by --select gives columns):

  deflections    front and rear suspension (pad mid-point) deflections Yof, Yor   (Figs. 3.12-3.15)
  accelerations  front and rear body accelerations at the attachment points        (Figs. 3.18-3.19)
  forces         front and rear suspension forces on the guideway, P/W              (Figs. 3.16-3.17)
  midspan        mid-span deflection of every span during one passage
  reactions      reaction of every support during one passage, in W (needs the field outputs)

against nondimensional time Vc tau / 2 pi, which is the front pad position in spans (0 = front pad
over the first support of a unit; the steady histories cover one unit, 0..k). With --compare a
second cube (typically the fully coupled run of the same job) is drawn dashed over the first, case
by case, matched by parameter values. A partially coupled cube has no force history: its forces
are the constant P/W = 1/2 of that model, and are drawn as such.

Example:
  /usr/bin/python3 scripts/plot_histories.py results/partial.h5 --compare results/coupled.h5 \\
      --kind accelerations,forces -o fig3-18.png
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Dict, List, Optional, Sequence

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402

KINDS = {
    # kind: (front history, rear history, y label)
    "deflections": ("Yof", "Yor", "suspension deflection [y*]"),
    "accelerations": ("accel_front", "accel_rear", "body acceleration [ω_v² y*]"),
    "forces": ("force_front", "force_rear", "suspension force P/W"),
}
MAX_CASES = 6


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("plot_histories.py", __doc__)
    p.add_argument("cube", help="result cube with /histories")
    p.add_argument("--compare", metavar="CUBE2", help="second cube drawn dashed (e.g. the coupled solver)")
    p.add_argument("--kind", default="",
                   help="comma-separated: deflections, accelerations, forces, midspan, reactions "
                        "(default deflections; with --compare accelerations,forces,deflections)")
    p.add_argument("--select", action="append", default=[], metavar="NAME=VALUE",
                   help="hold a swept dimension at one value (Vc=2, k=1, zip1=#0)")
    p.add_argument("--tau", action="store_true", help="x axis in tau = omega* t instead of Vc tau / 2 pi")
    p.add_argument("--g", action="store_true",
                   help="accelerations in g (needs M and Omega, or weight, span_length, EI and fv)")
    gc.add_set_argument(p)
    gc.add_common_arguments(p)
    return p


def finite_pair(x: np.ndarray, y: np.ndarray):
    m = np.isfinite(x) & np.isfinite(y)
    return x[m], y[m]


def history(cube: gc.Cube, name: str, index: Dict[str, int]) -> Optional[np.ndarray]:
    if name not in cube.histories:
        return None
    var = cube.histories[name]
    return np.asarray(var.data[cube.cell_tuple(index) + (slice(None),)], float)


def matching_index(primary: gc.Cube, index: Dict[str, int], other: gc.Cube) -> Dict[str, int]:
    """The cell of ``other`` with the same parameter values as ``index`` in ``primary``."""
    values = {}
    for d in primary.dims:
        for c in d.coords:
            values[c.name] = c.values[index[d.name]]
    out = {}
    for d in other.dims:
        c = d.coordinate()
        if c.name in values:
            if c.text:
                hits = [i for i, v in enumerate(c.values) if v == values[c.name]]
            else:
                diffs = np.abs(np.asarray(c.values, float) - float(values[c.name]))
                hits = [int(np.argmin(diffs))] if diffs.min() <= 1e-9 * max(1.0, abs(float(values[c.name]))) else []
            if not hits:
                raise gc.CubeError(f"{other.path}: no case with {c.name} = {values[c.name]}")
            out[d.name] = hits[0]
        elif d.size == 1:
            out[d.name] = 0
        else:
            raise gc.CubeError(f"{other.path}: dimension {d.name} is not in {primary.path}; cannot match cases")
    return out


def build(args, cube: Optional[gc.Cube] = None, other: Optional[gc.Cube] = None):
    plt = gc.use_agg()
    cube = cube or gc.Cube.open(args.cube)
    gc.apply_sets(cube, args.set)
    if args.compare and other is None:
        other = gc.Cube.open(args.compare)
    if not cube.histories:
        raise gc.CubeError(f"{cube.path}: no /histories; run the job with `outputs: [histories, ...]`")
    kinds = [k.strip() for k in args.kind.split(",") if k.strip()] or (
        ["accelerations", "forces", "deflections"] if other else ["deflections"])
    passage_kinds = {"midspan": ("midspan_deflection_span", "span"), "reactions": ("reaction_support", "support")}
    for k in kinds:
        if k not in KINDS and k not in passage_kinds:
            raise gc.CubeError(f"--kind {k}: expected one of {', '.join(list(KINDS) + list(passage_kinds))}")
    select = gc.parse_selections(args.select, cube)
    for name in select:
        if name not in [d.name for d in cube.dims]:
            raise gc.CubeError(f"--select {name}: not a swept dimension of {cube.path}")
    free = [d for d in cube.dims if d.name not in select and d.size > 1]
    cases = []
    for combo in np.ndindex(*[d.size for d in free]) if free else [()]:
        index = {d.name: 0 for d in cube.dims}
        index.update(select)
        index.update({d.name: i for d, i in zip(free, combo)})
        cases.append(index)
    if len(cases) > MAX_CASES:
        raise gc.CubeError(f"{len(cases)} cases to draw; hold dimensions with --select "
                           f"({', '.join(d.name for d in free)}) to at most {MAX_CASES}")

    fig, axes = plt.subplots(len(kinds), len(cases), figsize=(4.2 * len(cases) + 1.0, 2.8 * len(kinds) + 0.6),
                             squeeze=False, sharex="col")
    drawn = []
    sources = [(cube, "solid")] + ([(other, "dashed")] if other else [])
    for col, index in enumerate(cases):
        title = ", ".join(cube.all_dims()[d.name].label(index[d.name]) for d in cube.dims if d.size > 1)
        for row, kind in enumerate(kinds):
            ax = axes[row][col]
            for source, style in sources:
                idx = index if source is cube else matching_index(cube, index, source)
                who = source.solver_of(idx) or os.path.basename(source.path)
                scale = 1.0
                if kind == "accelerations" and args.g:
                    scale = gc.acceleration_to_g(source, idx)
                    if scale is None:
                        raise gc.CubeError(f"{source.path}: --g needs M and Omega (or weight, span_length, EI, fv)")
                vc = source.parameter("Vc", idx)
                xscale = 1.0
                if args.tau:
                    if vc is None:
                        raise gc.CubeError(f"{source.path}: --tau needs Vc (swept or fixed)")
                    xscale = 2.0 * math.pi / vc
                if kind in passage_kinds:  # one curve per span / support, against passage_s
                    prefix, what = passage_kinds[kind]
                    xs = history(source, "passage_s", idx)
                    names = sorted((n for n in source.histories if n.startswith(prefix)),
                                   key=lambda n: int(n[len(prefix):]))
                    pairs = [(n, f"{what} {n[len(prefix):]}") for n in names]
                else:
                    xs = history(source, "s", idx)
                    front, rear, _ = KINDS[kind]
                    pairs = [(front, "front"), (rear, "rear")]
                if xs is None:
                    continue
                for j, (name, what) in enumerate(pairs):
                    ys = history(source, name, idx)
                    constant = False
                    if ys is None and kind == "forces":
                        ys = np.where(np.isfinite(xs), 0.5, np.nan)  # constant-force model: P/W = 1/2
                        constant = True
                    if ys is None:
                        continue
                    x, y = finite_pair(xs * xscale, ys * scale)
                    if x.size == 0:  # e.g. span 3 of a single-span case in a cube that also has k = 3
                        continue
                    label = f"{what}, {who}" + (" (constant force)" if constant else "")
                    ax.plot(x, y, ls=style, color=f"C{j}", lw=1.4 if style == "solid" else 1.2, label=label)
                    drawn.append(gc.Series(x, y, dict(idx), label, extra={
                        "kind": kind, "history": name, "constant": constant,
                        "cube": os.path.abspath(source.path), "panel": [row, col], "y_factor": scale,
                        "x_factor": xscale}))
            ax.grid(True, alpha=0.3)
            gc.reference_line(ax, 0.5 if kind == "forces" else 0.0, color="0.6", lw=0.6)
            if kind in KINDS and not any(KINDS[kind][0] in s.histories for s, _ in sources):
                ax._guideway_empty_reason = (
                    f"{cube.path}: no {KINDS[kind][0]}/{KINDS[kind][1]} histories to draw for --kind {kind}"
                    + (" (the partially coupled solver records body accelerations only with a vehicle: "
                       "give Omega or fv; forces need solver: coupled)" if kind != "deflections" else ""))
            if kind == "reactions" and not any("reaction_support0" in s.histories for s, _ in sources):
                ax._guideway_empty_reason = (
                    f"{cube.path}: no reaction_support histories to draw for --kind reactions (they need "
                    "the field along the unit: keep an envelope output such as reaction_max in outputs)")
            if col == 0:
                ylabel = {"midspan": "mid-span deflection [y*]", "reactions": "support reaction [W]"}.get(
                    kind) or KINDS[kind][2]
                if kind == "accelerations" and args.g:
                    ylabel = "body acceleration [g]"
                ax.set_ylabel(ylabel, fontsize=9)
            if row == 0 and title:
                ax.set_title(title, fontsize=9)
            if row == len(kinds) - 1:
                ax.set_xlabel("τ = ω* t" if args.tau else "nondimensional time Vc τ / 2π (front pad, spans)",
                              fontsize=9)
            if any(not l.get_label().startswith("_") for l in ax.lines):
                ax.legend(fontsize=7, loc="best")
    fig.suptitle(args.title or f"{cube.name}: time histories" + (f" vs {other.name}" if other else ""), fontsize=10)
    fig.tight_layout()
    payload = {
        "script": "plot_histories",
        "cube": os.path.abspath(cube.path),
        "compare": os.path.abspath(other.path) if other else None,
        "kinds": kinds,
        "x": {"name": "tau" if args.tau else "s"},
        "series": [s.to_json() for s in drawn],
    }
    return fig, payload


def main(argv: Optional[Sequence[str]] = None) -> int:
    return gc.figure_main(parser, build, argv)


if __name__ == "__main__":
    sys.exit(main())
