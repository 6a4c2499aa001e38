#!/usr/bin/python3
"""A small static HTML report of one guideway cube, viewable offline.

Writes DIR/index.html (inline CSS, no scripts, no network) and the figures it shows as PNG files
next to it (relative links, so the folder can be copied or zipped):

* the job (name, study, solver, provenance, the job text) and the counts of done/failed/pending;
* the figures the cube supports: material against span length (design), response curves of Ym
  and Mtm, rms acceleration per harmonic over the comfort curve, and time histories;
* the case table (scrolls sideways inside the page when wide): for a design cube the design
  table (EI, area, height, f1, y_m/l_s, stress, concrete per length, limiting frequency, comfort
  ratio, iterations, converged), for a response cube its scalar outputs that any case computed,
  each with its unit (the report's scale for nondimensional ones, e.g. [y*]), and the solver
  that ran each case;
* failed cases with their messages.

Example:
  /usr/bin/python3 scripts/report.py results/fig-3-1.h5 -o results/fig-3-1-report
"""

from __future__ import annotations

import argparse
import html
import os
import sys
from typing import List, Optional, Sequence, Tuple

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import guideway_cube as gc  # noqa: E402
import plot_comfort  # noqa: E402
import plot_histories  # noqa: E402
import plot_material  # noqa: E402
import plot_response  # noqa: E402

MAX_ROWS = 500

CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 72em; color: #222; line-height: 1.4; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; font-size: 0.85em; }
div.wide { max-width: 100%; overflow-x: auto; }
table.cases { font-size: 0.78em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
table.cases th { white-space: normal; vertical-align: bottom; }
th { background: #f0f0f0; } td.text { text-align: left; }
tr.failed td { background: #fde8e8; } tr.pending td { color: #888; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; }
.meta td { text-align: left; } .note { color: #a33; font-size: 0.9em; }
"""

# Design table rows: (output, heading, US unit, SI unit). Reciprocal deflection ratio as 1/N.
DESIGN_COLUMNS = [
    ("EI", "EI"), ("area", "a"), ("height", "h"), ("f1", "f1"), ("Vc", "Vc"),
    ("deflection_ratio", "y_m / l_s"), ("stress", "σ_t"), ("concrete_per_length", "concrete"),
    ("limiting_frequency", "limiting f"), ("limiting_harmonic", "harmonic"),
    ("comfort_ratio", "comfort ratio"), ("iterations", "iterations"), ("converged", "converged"),
]
# Design table units for --units us: the report's (lb in^2, in^2, ft, psi, yd^3/mi).
US_OVERRIDES = {"m": ("ft", gc.FT), "m^2": ("in^2", gc.INCH**2), "N m^2": ("lb in^2", gc.LBF * gc.INCH**2)}


def parser() -> argparse.ArgumentParser:
    p = gc.script_parser("report.py", __doc__)
    p.add_argument("cube", help="result cube (.h5)")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="folder to write index.html and figures into")
    p.add_argument("--units", choices=["si", "us"], default="us",
                   help="units of the tables and dimensional axes (default us, as the report)")
    p.add_argument("--svg", action="store_true", help="also write SVG copies of the figures")
    return p


def esc(x) -> str:
    return html.escape(str(x), quote=True)


def fmt(v: float, unit: str = "") -> str:
    if v is None or not np.isfinite(v):
        return "—"
    a = abs(v)
    if a != 0 and (a >= 1e5 or a < 1e-3):
        mant, exp = f"{v:.3e}".split("e")
        return f"{float(mant):.4g}×10<sup>{int(exp)}</sup>"
    return f"{v:.4g}"


def unit_of(si_unit: str, system: str) -> Tuple[str, float]:
    if system == "us" and si_unit in US_OVERRIDES:
        return US_OVERRIDES[si_unit]
    return gc.display_unit(si_unit, system)


def scale_of(var: gc.Variable) -> str:
    """The unit of a nondimensional output, from its long_name ("..., in y*" -> "y*"), else ""."""
    if var.units not in ("", "1"):
        return ""
    head, sep, tail = var.long_name.rpartition(", in ")
    return tail.strip() if sep and tail.strip() else ""


def case_rows(cube: gc.Cube, system: str) -> Tuple[List[str], List[Tuple[str, List[str]]], int]:
    """(headings, [(row class, cells html)], cells omitted)."""
    sweep = [d.name for d in cube.dims]
    if cube.study == "design":
        columns = [(n, h) for n, h in DESIGN_COLUMNS if n in cube.outputs]
    else:
        # Scalar outputs that some case computed (an all-NaN column says nothing).
        columns = [(n, n) for n, v in cube.outputs.items()
                   if v.dims == sweep and np.isfinite(np.asarray(v.data, dtype=float)).any()]
    heads = []
    coords = [(d, c) for d in cube.dims for c in d.coords]
    for d, c in coords:
        unit, _ = unit_of(c.units, system) if not c.text else ("", 1.0)
        heads.append(esc(c.name) + (f" [{esc(unit)}]" if unit else ""))
    for name, head in columns:
        unit, _ = unit_of(cube.outputs[name].units, system)
        if name == "deflection_ratio":
            unit = ""
        unit = unit or scale_of(cube.outputs[name]) or ("1" if cube.study != "design" else "")
        heads.append(esc(head) + (f" [{esc(unit)}]" if unit else ""))
    response = cube.study != "design"
    if response:
        heads.append("solver_used")
    heads.append("status")
    rows = []
    total = 0
    for index in cube.cells():
        total += 1
        if len(rows) >= MAX_ROWS:
            continue
        cell = cube.cell_tuple(index)
        tds = []
        for d, c in coords:
            v = c.values[index[d.name]]
            if c.text:
                tds.append(f'<td class="text">{esc(v)}</td>')
            else:
                _, factor = unit_of(c.units, system)
                tds.append(f"<td>{fmt(float(v) / factor)}</td>")
        for name, _ in columns:
            var = cube.outputs[name]
            v = float(var.data[cell]) if var.data.ndim else float(var.data)
            if name == "deflection_ratio" and np.isfinite(v) and v > 0:
                tds.append(f"<td>1/{1.0 / v:,.0f}</td>")
                continue
            _, factor = unit_of(var.units, system)
            tds.append(f"<td>{fmt(v / factor)}</td>")
        status = int(cube.status[cell]) if cube.status.ndim else int(cube.status)
        if response:
            tds.append(f'<td class="text">{esc(cube.solver_of(index) if status == 1 else "")}</td>')
        word = {0: "pending", 1: "done", 2: "failed"}.get(status, str(status))
        tds.append(f'<td class="text">{word}</td>')
        rows.append(({0: "pending", 2: "failed"}.get(status, ""), tds))
    return heads, rows, max(0, total - MAX_ROWS)


def figure_jobs(cube: gc.Cube, system: str) -> List[Tuple[str, str, object, List[str]]]:
    """(file stem, caption, script module, argv) of the figures this cube supports."""
    jobs = []
    names = {c.name: d for d in cube.dims for c in d.coords}
    numeric = [d for d in cube.dims if d.size > 1 and not d.coordinate().text]
    if cube.study == "design":
        if "span_length" in names and names["span_length"].size > 1:
            for y, what in (("concrete_per_length", "span material per guideway length"),
                            ("EI", "flexural rigidity of the design")):
                if y in cube.outputs:
                    jobs.append((f"material-{y}", f"{what} against span length (like the report's Figs. 5.1-5.2)",
                                 plot_material, [y]))
        return jobs
    x = "Vc" if "Vc" in names and names["Vc"].size > 1 else (numeric[0].coordinate().name if numeric else None)
    if x:
        for y in ("Ym", "Mtm"):
            if y in cube.outputs:
                jobs.append((f"response-{y}", f"{y} against {x} (like the report's Figs. 3.1-3.11)",
                             plot_response, [y, x]))
    if all(n in cube.outputs for n in ("rms_front", "rms_rear", "freq_ratio")):
        jobs.append(("comfort", "rms body acceleration per harmonic over the comfort curve "
                     "(like the report's Figs. 4.1 and 4.4)", plot_comfort, []))
    if cube.histories:
        jobs.append(("histories", "suspension deflections against nondimensional time "
                     "(like the report's Figs. 3.12-3.15)", plot_histories, ["deflections"]))
        if "accel_front" in cube.histories:
            jobs.append(("histories-accel", "body accelerations against nondimensional time",
                         plot_histories, ["accelerations"]))
    return jobs


def run_figure(module, extra: List[str], cube: gc.Cube, out: str, system: str, svg: bool):
    if module is plot_response:
        y, x = extra
        argv = [cube.path, "--y", y, "--x", x, "--units", system, "-o", out]
    elif module is plot_material:
        argv = [cube.path, "--y", extra[0], "--units", system, "-o", out]
    elif module is plot_comfort:
        argv = [cube.path, "--units", system, "-o", out]
    else:
        argv = [cube.path, "--kind", extra[0], "-o", out]
        free = [d for d in cube.dims if d.size > 1]
        cases = int(np.prod([d.size for d in free])) if free else 1
        if cases > plot_histories.MAX_CASES:  # the first value of all but the last swept dimension
            for d in free[:-1]:
                argv += ["--select", f"{d.name}=#0"]
    if svg:
        argv.append("--svg")
    args = module.parser().parse_args(argv)
    fig, _ = module.build(args, cube)
    try:
        gc.check_every_panel_drawn(fig)
    except gc.CubeError:
        import matplotlib.pyplot as plt

        plt.close(fig)
        raise
    gc.save_figure(fig, out, svg)
    import matplotlib.pyplot as plt

    plt.close(fig)


def render(cube: gc.Cube, out_dir: str, system: str, svg: bool) -> str:
    os.makedirs(out_dir, exist_ok=True)
    counts = cube.counts()
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{esc(cube.name)} — guideway report</title>", f"<style>{CSS}</style></head><body>",
        f"<h1>{esc(cube.name)}</h1>",
        '<table class="meta">',
    ]
    meta = [("file", os.path.basename(cube.path)), ("study", cube.study), ("solver", cube.solver)]
    for key in ("created", "engine_version", "git_commit", "job_sha256"):
        if key in cube.attrs:
            meta.append((key, gc._text(cube.attrs[key])))
    meta.append(("dimensions", ", ".join(cube.describe_dims()) or "none (one case)"))
    meta.append(("cases", f"{counts['done']} done, {counts['failed']} failed, {counts['pending']} pending"))
    for k, v in meta:
        parts.append(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>")
    parts.append("</table>")

    parts.append("<h2>Figures</h2>")
    figures = figure_jobs(cube, system)
    if not figures:
        parts.append('<p class="note">No figure applies to this cube.</p>')
    for stem, caption, module, extra in figures:
        png = f"{stem}.png"
        try:
            run_figure(module, extra, cube, os.path.join(out_dir, png), system, svg)
        except gc.CubeError as e:
            parts.append(f'<p class="note">{esc(caption)}: not drawn ({esc(e)})</p>')
            continue
        link = f' (<a href="{esc(stem)}.svg">SVG</a>)' if svg else ""
        parts.append(f'<figure><img src="{esc(png)}" alt="{esc(caption)}">'
                     f"<figcaption>{esc(caption)}{link}</figcaption></figure>")

    heads, rows, omitted = case_rows(cube, system)
    parts.append("<h2>Design table</h2>" if cube.study == "design" else "<h2>Cases</h2>")
    parts.append('<div class="wide"><table class="cases"><tr>' + "".join(f"<th>{h}</th>" for h in heads) + "</tr>")
    for cls, tds in rows:
        parts.append(f'<tr class="{cls}">' + "".join(tds) + "</tr>")
    parts.append("</table></div>")
    if omitted:
        parts.append(f'<p class="note">{omitted} more cases not listed.</p>')

    failed = [(cube.case_id[cube.cell_tuple(i)], cube.error[cube.cell_tuple(i)], i)
              for i in cube.cells() if cube.status[cube.cell_tuple(i)] == 2]
    if failed:
        parts.append("<h2>Failed cases</h2><ul>")
        for cid, err, index in failed[:MAX_ROWS]:
            where = ", ".join(cube.all_dims()[d].label(i, system) for d, i in index.items())
            parts.append(f"<li><code>{esc(cid)}</code> ({esc(where)}): {esc(err)}</li>")
        parts.append("</ul>")

    if "job_yaml" in cube.attrs:
        parts.append("<h2>Job file</h2><pre>" + esc(gc._text(cube.attrs["job_yaml"])) + "</pre>")
    parts.append("</body></html>")
    index = os.path.join(out_dir, "index.html")
    with open(index, "w", encoding="utf-8") as fh:
        fh.write("\n".join(parts) + "\n")
    return index


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parser().parse_args(argv)
    cube = gc.Cube.open(args.cube)
    print(render(cube, args.out, args.units, args.svg))
    return 0


if __name__ == "__main__":
    sys.exit(gc.run_main(main))
