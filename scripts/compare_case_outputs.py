#!/usr/bin/env python3
"""Largest relative change of every output of a set of `guideway case ... --json` runs between two
binaries (the speed work's check that outputs change at most by rounding: issue 10).

Usage: scripts/compare_case_outputs.py REFERENCE_BINARY CANDIDATE_BINARY [--histories]
Prints one line per case (max relative change, the output where it occurs) and the overall
maximum; exit 1 if any case fails to run or its outputs differ in names or shapes.
Relative change: |a - b| / max(|a|, |b|), 0 where both are 0 (and for equal strings)."""
import json
import math
import subprocess
import sys

# Partial solver (the field, the free vibration and the chain: what the speed work touches)
# across k = 1..5, damped and undamped, with camber, with piers (one way and feedback), with a
# headway, point forces, trains (a consist and an HSLM train) and a deck-acceleration cutoff;
# then the fully coupled and auto solvers, which share the field code.
REF = ["Vc=0.66", "La=0.5", "Lp=0.3", "Omega=1.667", "M=0.2"]
DESIGN = ['span_length="100 ft"', 'height="6.21 ft"', 'speed="150 mph"', 'weight="80000 lb"',
          'pad_length="30 ft"', 'attachment_length="50 ft"', 'fv="2 Hz"', "xi_v=0.25", "K=10"]
HSLM = ['span_length="20 m"', 'speed="300 km/h"', 'fv="4 Hz"', 'EI="1e10 N*m^2"',
        'mass_per_length="10000 kg/m"']
CASES = [
    ["k=1"] + REF, ["k=2"] + REF, ["k=3"] + REF, ["k=4"] + REF, ["k=5"] + REF,
    ["k=3", "xi_m=0.02"] + REF, ["k=5", "xi_m=0.05", "modes=8"] + REF,
    ["k=3", "camber=0.2"] + REF, ["k=2", "camber=-0.1", "xi_m=0.01"] + REF,
    ["k=3", "Vc=2.3858", "La=0.0526", "Lp=0.0405", "xi_m=0.0226", "modes=4", "Omega=1.3946",
     "K=10.214", "Mu=0.025", "Iv=1.799", "xi_v=0.179", "harmonics=6"],
    ["k=2", "Vc=1.2", "La=0.7", "Lp=0", "Omega=2"], ["k=4", "Vc=0.3", "La=0.2", "Lp=0.1", "Omega=1"],
    ["k=3", "Vc=3.5", "La=0.5", "Lp=0.3", "Omega=1.667", "xi_m=0.01"],
    ["k=3", 'headway="450 ft"'] + DESIGN,
    ["k=3"] + DESIGN, ["k=3", 'pier_height="20 ft"'] + DESIGN,
    ["k=3", 'pier_height="20 ft"', "pier_feedback=1"] + DESIGN,
    ["k=2", 'pier_height="40 ft"', "xi_m=0.02"] + DESIGN,
    ["k=3", 'modes_up_to="30 Hz"'] + DESIGN,
    ["k=3", "cars=3", 'car_spacing="150 ft"'] + DESIGN,
    ["solver=coupled", "k=2", "cars=2", 'car_spacing="120 ft"', "xi_m=0.02", 'pier_height="20 ft"'] + DESIGN,
    ["k=1", "train=HSLM-A4", "xi_m=0.01"] + HSLM, ["k=2", "train=HSLM-A1"] + HSLM,
    # The fully coupled solver shares the field, the free vibration and the sampler.
    ["solver=coupled", "k=3"] + REF, ["solver=coupled", "k=2", "xi_m=0.02", "camber=0.1"] + REF,
    ["solver=coupled", "k=3", 'pier_height="20 ft"', "pier_feedback=1"] + DESIGN,
    ["solver=auto", "k=2", "Vc=0.757", "La=0.875", "Lp=0.259", "xi_m=0", "modes=2", "Omega=3.138",
     "M=0.186", "K=10", "Mu=0.25", "Iv=1", "xi_v=0.25", "harmonics=4"],
]


def run(binary, case, histories):
    cmd = [binary, "case", *case, "--json"] + (["--histories"] if histories else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    out = json.loads(p.stdout)
    if out.get("status") != "done":
        raise RuntimeError(f"{' '.join(cmd)}: status {out.get('status')}: {out.get('error')}")
    return {"outputs": out["outputs"], "histories": out.get("histories")}


def walk(a, b, name, acc):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            raise ValueError(f"{name}: keys differ: {sorted(set(a) ^ set(b))}")
        for k in a:
            walk(a[k], b[k], f"{name}.{k}" if name else k, acc)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            raise ValueError(f"{name}: length {len(a)} vs {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{name}[{i}]", acc)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        acc["values"] += 1
        if a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b)):
            return
        acc["differ"] += 1
        rel = abs(a - b) / max(abs(a), abs(b))
        if rel > acc["max"]:
            acc["max"], acc["where"] = rel, f"{name}: {a!r} vs {b!r}"
    elif a != b:
        raise ValueError(f"{name}: {a!r} vs {b!r}")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    ref, cand = sys.argv[1], sys.argv[2]
    histories = "--histories" in sys.argv[3:]
    worst, values, differ = 0.0, 0, 0
    for case in CASES:
        acc = {"max": 0.0, "where": "", "values": 0, "differ": 0}
        walk(run(ref, case, histories), run(cand, case, histories), "", acc)
        values += acc["values"]
        differ += acc["differ"]
        worst = max(worst, acc["max"])
        print(f"{acc['max']:.3e}  {acc['differ']:5d}/{acc['values']:<6d} {' '.join(case)}"
              + (f"   [{acc['where']}]" if acc["max"] > 0 else ""))
    print(f"max relative change {worst:.3e} over {values} values in {len(CASES)} cases "
          f"({differ} not bit for bit)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
