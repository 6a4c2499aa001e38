#!/usr/bin/python3
"""Why the report's stress and deflection columns of Tables 5.2-5.4 differ from ours (docs/design.md,
section "How the report's stress columns relate to ours").

For each of the 54 designs of tests/data/report_tables_5_2_to_5_4.csv it runs `guideway case` and
prints four comparisons with the report (median |ratio - 1| and the share within 5 %):

1. our design (`study=design`, the fixed point of Vc) column by column;
2. candidate definitions of the tabulated deflection y_m on our designs, each also through the
   report's stress relation sigma = pi^2 E (h/2) y_m / l_s^2 with our h;
3. the REPORT's span (its EI and area) in our solver: Y_m at the Vc of that span, and at the
   Appendix F value of Vc (1/3, 1/2, 2/3, 5/6, 1, ...) nearest to it;
4. the report's hand procedure of Chapter 4 (Table 4.4 example) run with our kernels: every
   iteration is evaluated at an Appendix F value of Vc, starting at 0.66, and moves to the tabulated
   value nearest to the resulting Vc until that value repeats. Other grids are shown for contrast.
5. the rules for a design where that procedure cycles (on the five tabulated Vc, as
   `design_vc: appendix-f`): the stiffest step, the step of the repeated Vc, linear interpolation
   between the two tabulated Vc that bracket the fixed point, and the exact fixed point between
   them (the engine's rule), with the stress share within 5 % over all 54 designs.

Usage:

    GUIDEWAY_BINARY=build/release/guideway /usr/bin/python3 scripts/stress_columns_study.py [--rows]

--rows also prints the designs of part 4 row by row. It makes about 1,400 `guideway case` calls
(about a minute).

"""
import csv
import json
import math
import os
import subprocess
import sys

BINARY = os.environ.get("GUIDEWAY_BINARY", "build/release/guideway")
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data",
                    "report_tables_5_2_to_5_4.csv")

FT, IN = 0.3048, 0.0254
LBF = 0.45359237 * 9.80665
PSI = LBF / (IN * IN)
E = 5e6 * PSI                                 # Table 5.1 concrete
RHO = 150 * 0.45359237 / FT**3                # 150 lb/ft^3, kg/m^3
V = 150 * 0.44704                             # 150 mph
APPENDIX_F = [n / 6 for n in range(1, 13)]    # seed Appendix F: Vc = 0.33, 0.5, 0.66, 0.83, 1.0


def run(args):
    out = subprocess.run([BINARY, "case", *args, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"guideway case {' '.join(args)} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)["outputs"]


def vehicle(row):
    return [f"weight={row['weight_lb']} lb", f"pad_length={row['pad_ft']} ft",
            f"attachment_length={row['attach_ft']} ft", f"fv={row['fv_hz']} Hz",
            f"k={row['k']}", f"span_length={row['span_ft']} ft", "xi_v=0.25", "K=10", "Mu=0",
            "Iv=1", "xi_m=0"]


def response(row, EI, mass, extra=(), speed=V):
    """A response case on a span of rigidity EI [N m^2] and mass [kg/m]; `extra` overrides keys."""
    keys = [a.split("=")[0] for a in extra]
    base = [a for a in vehicle(row) if a.split("=")[0] not in keys]
    return run([*base, f"EI={EI!r} N*m^2", f"mass_per_length={mass!r} kg/m",
                f"speed={speed!r} m/s", *extra])


def span(row):
    return float(row["span_ft"]) * FT


def y_star(row, EI):
    W = float(row["weight_lb"]) * LBF
    return 2 * W * span(row)**3 / (math.pi**4 * EI)


def sigma(row, h, ym):
    """The report's stress relation (issue 10): pi^2 E (h/2) y_m / l_s^2."""
    return math.pi**2 * E * (h / 2) * ym / span(row)**2


def f_star(row, EI, area):
    return math.pi / (2 * span(row)**2) * math.sqrt(EI / (RHO * area))


def twin_i(h):
    """Seed Fig. 4.3 twin I-beam (docs/design.md): two I-beams, flanges 60 x 5 in, web 10 in; SI."""
    b, t, w = 60 * IN, 5 * IN, 10 * IN
    I = 2 * (2 * (b * t**3 / 12 + b * t * (h - t)**2 / 4) + w * (h - 2 * t)**3 / 12)
    return I, 2 * (2 * b * t + w * (h - 2 * t))


def twin_i_height(I):
    lo, hi = 10 * IN, 30 * FT
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if twin_i(mid)[0] < I else (lo, mid)
    return 0.5 * (lo + hi)


_steps = {}


def design_step(row, vc):
    """One pass of seed Table 4.2 steps 2-7 at a trial Vc (design.h design_step): the comfort ratio
    of a response case at that Vc (any EI; the mass follows from Vc) scales the EI; then the twin
    I-beam section of that EI and its Vc_next. Ym (constant forces) depends on Vc only."""
    key = (row["table"], row["weight_lb"], row["k"], row["fv_hz"], row["span_ft"], vc)
    if key not in _steps:
        EI0 = 1e10
        mass = EI0 * (math.pi * vc / (2 * span(row) * V))**2
        o = response(row, EI0, mass, ["comfort=dot-tlv-1975"])
        EI = EI0 * o["comfort_ratio"]
        h = twin_i_height(EI / E)
        area = twin_i(h)[1]
        _steps[key] = dict(vc=vc, EI=EI, h=h, area=area, f1=f_star(row, EI, area),
                           vc_next=V / (span(row) * f_star(row, EI, area)), out=o, EI0=EI0,
                           mass=mass)
    return _steps[key]


def grid_design(row, grid, start=0.66):
    """The report's hand procedure on a grid of Vc values: start at the value nearest `start`,
    then the value nearest each step's Vc_next, until a value repeats."""
    g = min(grid, key=lambda x: abs(x - start))
    seen = []
    while True:
        st = design_step(row, g)
        seen.append(g)
        nxt = min(grid, key=lambda x: abs(x - st["vc_next"]))
        if nxt == g or nxt in seen:
            return st, seen, nxt != g
        if len(seen) > len(grid):
            sys.exit(f"grid_design: no end after {seen} (Vc_next {st['vc_next']})")
        g = nxt


def stats(devs):
    """Median |r-1| (the upper median, as the unit tests take it) and the share within 5 %."""
    a = sorted(abs(d) for d in devs)
    return a[len(a) // 2], sum(1 for d in a if d <= 0.05) / len(a)


def flagged(row, col):
    return (col + ":") in (row.get("flags") or "")


def table(title, cand, head=("y_m", "stress")):
    """A markdown table: per row, median |r-1| and the share within 5 % of one or two quantities."""
    two = any(b for a, b in cand.values())
    print(f"\n{title}\n")
    cells = [f"{h}: median \\|r-1\\| | within 5 %" for h in (head if two else head[:1])]
    print(f"| quantity | {' | '.join(cells)} | n |")
    print("|---|---|---|---|" + ("---|---|" if two else ""))
    for name, (a, b) in cand.items():
        parts = [f"{stats(a)[0]:.2%} | {stats(a)[1]:.0%}"]
        if two:
            parts.append(f"{stats(b)[0]:.2%} | {stats(b)[1]:.0%}")
        print(f"| {name} | {' | '.join(parts)} | {len(a)} |")


def main():
    sys.stdout.reconfigure(line_buffering=True)
    show_rows = "--rows" in sys.argv
    rows = [r for r in csv.DictReader(l for l in open(DATA) if not l.startswith("#"))]

    cols = {c: [] for c in ("EI", "height", "y_m", "stress (stress_from: deflection)")}
    cand = {}

    def add(name, ym_ratio, s_ratio):
        a, b = cand.setdefault(name, ([], []))
        a.append(ym_ratio)
        b.append(s_ratio)

    rep_span = {}
    comfort_rep = []  # comfort ratio of the report's span at its own Vc (1 = just meets Fig. 4.1)

    def add_rep(name, ratio):
        rep_span.setdefault(name, ([], []))[0].append(ratio)

    for row in rows:
        l = span(row)
        EI_rep = float(row["EI_lb_in2"]) * LBF * IN * IN
        a_rep = float(row["area_in2"]) * IN * IN
        h_rep = float(row["height_ft"]) * FT
        ym_rep = l / float(row["ls_over_ym"])
        s_rep = float(row["stress_psi"]) * PSI

        # 1. Our design at the report's inputs.
        d = run(["study=design", *vehicle(row), "speed=150 mph", "stress_from=deflection"])
        EI_d, a_d, h_d, ys_d = d["EI"], d["area"], d["height"], d["y_star"]
        Ym_pass = d["stress"] * l**2 / (math.pi**2 * E * (h_d / 2) * ys_d)
        if not flagged(row, "EI_lb_in2"):
            cols["EI"].append(EI_d / EI_rep - 1)
        cols["height"].append(h_d / h_rep - 1)
        if not flagged(row, "ls_over_ym"):
            cols["y_m"].append(Ym_pass * ys_d / ym_rep - 1)
        cols["stress (stress_from: deflection)"].append(d["stress"] / s_rep - 1)

        # 2. Candidate y_m on our designs (y_m flags and stress flags both leave a row out).
        if not flagged(row, "ls_over_ym") and not flagged(row, "stress_psi"):
            def cand_ym(name, ym):
                add(name, ym / ym_rep - 1, sigma(row, h_d, ym) / s_rep - 1)
            m_d = RHO * a_d
            cand_ym("mid-span max during the passage, Ym_passage (today)", Ym_pass * ys_d)
            cand_ym("design output `ym` (passage and free vibration)", d["ym"])
            r = response(row, EI_d, m_d)
            cand_ym("deflection_max (envelope: anywhere, passage and after)", r["deflection_max"])
            cand_ym("largest deflection under a pad on the chain (Yof/Yor_max)",
                    max(r["Yof_max"], r["Yor_max"]) * ys_d)
            for extra, name in ((["modes=%d" % (2 * int(row["k"]))], "modes = 2k (report: k)"),
                                (["steps_per_span=2048"], "steps_per_span 2048 (default 256)"),
                                (["pad_length=0 ft"], "point forces (pad length 0)")):
                cand_ym("Ym_passage, " + name, response(row, EI_d, m_d, extra)["Ym_passage"] * ys_d)
            cand_ym("quasi-static (speed x 0.02)",
                    response(row, EI_d, m_d, speed=V * 0.02)["Ym_passage"] * ys_d)
            best = max(response(row, EI_d, m_d, speed=V * f)["Ym_passage"]
                       for f in (0.5, 0.6, 0.7, 0.8, 0.9, 1.0))
            cand_ym("max over 0.5-1.0 x the design speed", best * ys_d)

        # 3. The report's span (its EI and area) in our solver: Y_m against the report's
        # Y_m = y_m / y*(EI_report).
        if not flagged(row, "ls_over_ym") and not flagged(row, "EI_lb_in2"):
            Ym_rep = ym_rep / y_star(row, EI_rep)
            a_use = a_rep if not flagged(row, "area_in2") else twin_i(h_rep)[1]
            vc_rep = V / (l * f_star(row, EI_rep, a_use))
            r = response(row, EI_rep, RHO * a_use, ["comfort=dot-tlv-1975"])
            add_rep("at the Vc of the report's span (its EI and area)", r["Ym_passage"] / Ym_rep - 1)
            comfort_rep.append(r["comfort_ratio"])
            g = min(APPENDIX_F, key=lambda x: abs(x - vc_rep))
            Ym_g = design_step(row, g)["out"]["Ym_passage"]
            add_rep("at the Appendix F Vc nearest to it", Ym_g / Ym_rep - 1)

    table("1. Our designs (fixed point of Vc) against the report, column by column",
          {k: (v, None) for k, v in cols.items()}, ("ratio", "-"))
    table("2. Candidate y_m on our designs: y_m, and sigma = pi^2 E (h/2) y_m / l_s^2 with our h",
          cand)
    table("3. The report's span in our solver: Y_m against the report's y_m / y*(EI_report)",
          rep_span, ("Y_m", "-"))
    c = sorted(comfort_rep)
    print(f"\nThe report's spans at their own Vc (EI, area as printed): comfort ratio median "
          f"{c[len(c) // 2]:.3f}, from {c[0]:.3f} to {c[-1]:.3f}; "
          f"{sum(x > 1.05 for x in c)} of {len(c)} above 1.05, {sum(x < 0.95 for x in c)} below 0.95")

    # 4. The report's hand procedure on a grid of Vc, with our kernels.
    grids = {"Appendix F: Vc = n/6 (0.33, 0.5, 0.66, 0.83, 1.0, ...)": APPENDIX_F,
             "contrast: n/12": [n / 12 for n in range(1, 25)],
             "contrast: n/3": [n / 3 for n in range(1, 7)],
             "contrast: n/6 + 1/12": [n / 6 + 1 / 12 for n in range(0, 12)]}
    for gname, grid in grids.items():
        dev = {c: [] for c in ("EI", "height", "y_m", "stress")}
        ended = {c: [] for c in dev}
        alt = {}
        cycles = 0
        for row in rows:
            st, seen, cycle = grid_design(row, grid)
            cycles += cycle
            l = span(row)
            ys = y_star(row, st["EI"])
            o = st["out"]
            ym = o["Ym_passage"] * ys
            rep = {"EI": float(row["EI_lb_in2"]) * LBF * IN * IN,
                   "height": float(row["height_ft"]) * FT, "y_m": l / float(row["ls_over_ym"]),
                   "stress": float(row["stress_psi"]) * PSI}
            mine = {"EI": st["EI"], "height": st["h"], "y_m": ym, "stress": sigma(row, st["h"], ym)}
            col = {"EI": "EI_lb_in2", "height": "height_ft", "y_m": "ls_over_ym",
                   "stress": "stress_psi"}
            for c in dev:
                if not flagged(row, col[c]):
                    dev[c].append(mine[c] / rep[c] - 1)
                    if not cycle:
                        ended[c].append(mine[c] / rep[c] - 1)
            if grid is APPENDIX_F and not flagged(row, "ls_over_ym") and not flagged(row, "stress_psi"):
                EI0, m0 = st["EI0"], st["mass"]
                scale = EI0 / st["EI"]  # the response case ran at EI0: lengths scale with 1/EI
                others = {"Ym_passage (today's stress_from: deflection)": ym,
                          "passage and free vibration (Ym)": o["Ym"] * ys,
                          "deflection_max (envelope)": o["deflection_max"] * scale,
                          "Yof/Yor_max": max(o["Yof_max"], o["Yor_max"]) * ys,
                          "modes = 2k": response(row, EI0, m0, ["modes=%d" % (2 * int(row["k"]))],
                                                 )["Ym_passage"] * ys}
                for name, v in others.items():
                    a, b = alt.setdefault(name, ([], []))
                    a.append(v / rep["y_m"] - 1)
                    b.append(sigma(row, st["h"], v) / rep["stress"] - 1)
            if show_rows and grid is APPENDIX_F:
                print(f"{row['table']} {row['weight_lb']:>6} k{row['k']} {row['fv_hz']}Hz "
                      f"{row['span_ft']:>3}ft Vc {' '.join(f'{x:.3f}' for x in seen)}"
                      f"{' (cycle)' if cycle else ''}: "
                      + " ".join(f"{c} {mine[c] / rep[c]:.3f}" for c in dev))
        table(f"4. The report's procedure on the grid {gname} ({cycles} of {len(rows)} designs "
              "end in a cycle)", {k: (v, None) for k, v in dev.items()}, ("ratio", "-"))
        if grid is APPENDIX_F:
            table("4a. The same, on the designs where the procedure ends (no cycle)",
                  {k: (v, None) for k, v in ended.items()}, ("ratio", "-"))
        if alt:
            table("4b. Candidate y_m at those designs (and sigma with their h)", alt)

    cycle_rules(rows)


def cycle_rules(rows):
    """Part 5: the designs that cycle on the five tabulated Vc, under four rules."""
    grid = [1 / 3, 0.5, 2 / 3, 5 / 6, 1.0]
    rules = ("stiffest step", "step of the repeated Vc", "interpolation between the bracket",
             "exact fixed point (engine)")
    ratios = {r: [] for r in rules}
    print("\n5. Designs that cycle on the five tabulated Vc: stress / report under each rule")
    print("\n| design | " + " | ".join(rules) + " |")
    print("|---" * (len(rules) + 1) + "|")
    for row in rows:
        st, seen, cycle = grid_design(row, grid)
        s_rep = float(row["stress_psi"]) * PSI

        def stress_of(EI, Ym):
            ym = Ym * y_star(row, EI)
            return sigma(row, twin_i_height(EI / E), ym) / s_rep

        if not cycle:
            for r in rules:
                ratios[r].append(stress_of(st["EI"], st["out"]["Ym_passage"]))
            continue
        steps = [design_step(row, g) for g in seen]
        repeated = min(grid, key=lambda x: abs(x - steps[-1]["vc_next"]))
        cyc = steps[seen.index(repeated):]
        stiff = max(cyc, key=lambda d: d["EI"])
        rep = design_step(row, repeated)
        a = max((d for d in cyc if d["vc"] < d["vc_next"]), key=lambda d: d["vc"])
        b = min((d for d in cyc if d["vc"] > d["vc_next"] and d["vc"] > a["vc"]),
                key=lambda d: d["vc"])
        fa, fb = a["vc"] - a["vc_next"], b["vc"] - b["vc_next"]
        t = fa / (fa - fb)
        EI_i = a["EI"] + t * (b["EI"] - a["EI"])
        Ym_i = a["out"]["Ym_passage"] + t * (b["out"]["Ym_passage"] - a["out"]["Ym_passage"])
        d = run(["study=design", *vehicle(row), "speed=150 mph", "stress_from=deflection",
                 "design_vc=appendix-f"])
        got = {rules[0]: stress_of(stiff["EI"], stiff["out"]["Ym_passage"]),
               rules[1]: stress_of(rep["EI"], rep["out"]["Ym_passage"]),
               rules[2]: stress_of(EI_i, Ym_i),
               rules[3]: d["stress"] / s_rep}
        for r in rules:
            ratios[r].append(got[r])
        print(f"| {row['table']} {row['weight_lb']} lb k {row['k']} {row['fv_hz']} Hz "
              f"{row['span_ft']} ft | " + " | ".join(f"{got[r]:.3f}" for r in rules) + " |")
    print("| **all 54: within 5 %** | " + " | ".join(
        f"{sum(abs(x - 1) <= 0.05 for x in ratios[r])} of {len(ratios[r])}" for r in rules) + " |")


if __name__ == "__main__":
    main()
