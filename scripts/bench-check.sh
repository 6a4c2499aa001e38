#!/usr/bin/env bash
# bench --check (issue 12, item 10): builds and runs the benchmarks of the performance targets,
# checks each benchmark's result against its converged reference (ref_rel_err counters: finer
# steps for the solvers and the design, direct calls for the sweep's stored outputs) and reports
# every target as met or missed, with medians and ratios.
# Exit 0: every result check passed (timing targets are reported, never fail the run: the
# machine may be shared); 1: a result is wrong; 2: usage; 3: the benchmark could not run.
# Usage: scripts/bench-check.sh [--repetitions N] [--quick] [--json FILE]
#   --quick  skip the 100,000-case sweeps (the -j2/-j1 and storage targets are then "not run")
set -euo pipefail
cd "$(dirname "$0")/.."
REPS=5
QUICK=0
JSON=build/release/bench-check.json
while [ $# -gt 0 ]; do
  case "$1" in
    --repetitions) REPS=$2; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --json) JSON=$2; shift 2 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) echo "bench-check: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work}
[ -f build/release/build.ninja ] || cmake --preset release >/dev/null
cmake --build build/release --target guideway_bench >/dev/null || { echo "bench-check: build failed" >&2; exit 3; }

FILTER='BM_PartialCase/k:3/modes:3$|BM_Coupled/k:3/modes:3/Vc100:100/steps:256$|BM_DesignCase/k:3/span_ft:100$'
[ "$QUICK" -eq 1 ] || FILTER="$FILTER|BM_Sweep100kReference/|BM_SweepResume100k/"
build/release/guideway_bench --benchmark_filter="$FILTER" --benchmark_repetitions="$REPS" \
  --benchmark_out="$JSON" --benchmark_out_format=json >/dev/null 2>build/release/bench-check.log ||
  { echo "bench-check: the benchmark failed (see build/release/bench-check.log)" >&2; exit 3; }

exec /usr/bin/python3 - "$JSON" "$QUICK" <<'EOF'
import json, statistics, sys

data = json.load(open(sys.argv[1]))
quick = sys.argv[2] == "1"
runs = {}
for b in data["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    runs.setdefault(b["run_name"], []).append(b)

def med(name, key):
    vals = [b[key] for b in runs.get(name, []) if key in b]
    return statistics.median(vals) if vals else None

def to_unit(b_name, seconds_key="real_time"):
    """Median time of a benchmark in seconds."""
    rs = runs.get(b_name, [])
    if not rs:
        return None
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[rs[0]["time_unit"]]
    return statistics.median(b[seconds_key] for b in rs) * scale

rows, wrong = [], []
def target(what, value, fmt, limit, ok):
    state = "not run" if value is None else ("met" if ok(value) else "MISSED")
    shown = "-" if value is None else fmt.format(value)
    rows.append((what, shown, limit, state))

PART = "BM_PartialCase/k:3/modes:3"
COUP = "BM_Coupled/k:3/modes:3/Vc100:100/steps:256"
DES = "BM_DesignCase/k:3/span_ft:100"
SW1, SW2 = "BM_Sweep100kReference/1/iterations:1/real_time", "BM_Sweep100kReference/2/iterations:1/real_time"
RES = "BM_SweepResume100k/2/iterations:1/real_time"

t = to_unit(PART, "cpu_time"); target("partial reference case (k 3, 3 modes), median", t and t * 1e6, "{:.0f} us", "<= 250 us", lambda v: v <= 250)
t = to_unit(COUP, "cpu_time"); target("coupled reference case (k 3, Vc 1), median", t and t * 1e3, "{:.2f} ms", "<= 5 ms", lambda v: v <= 5)
t = to_unit(DES, "cpu_time"); target("design (Table 5.3, k 3, 100 ft), median", t and t * 1e3, "{:.2f} ms", "<= 5 ms", lambda v: v <= 5)
if not quick:
    c1, c2 = med(SW1, "cases_per_s"), med(SW2, "cases_per_s")
    target("sweep 100k (k 3) -j2 / -j1 throughput", c1 and c2 and c2 / c1, "{:.2f}x", ">= 1.8x", lambda v: v >= 1.8)
    s2 = med(SW2, "storage_frac")
    target("sweep 100k -j2 storage share of CPU", s2 and 100 * s2, "{:.1f} %", "<= 5 %", lambda v: v <= 5)
    t = to_unit(RES); target("resume of the finished 100k sweep", t, "{:.2f} s", "<= 2 s", lambda v: v <= 2)
else:
    for what, limit in (("sweep 100k -j2 / -j1 throughput", ">= 1.8x"), ("sweep 100k -j2 storage share of CPU", "<= 5 %"), ("resume of the finished 100k sweep", "<= 2 s")):
        target(what, None, "", limit, None)

# Result checks: each benchmark's result against its converged reference.
limits = {PART: 1e-3, COUP: 1e-3, DES: 1e-3, SW1: 1e-12, SW2: 1e-12}
checks = []
for name, lim in limits.items():
    if name not in runs:
        continue
    err = max(b.get("ref_rel_err", float("inf")) for b in runs[name])
    inc = max(b.get("incomplete", 0) for b in runs[name])
    ok = err <= lim and inc == 0
    checks.append((name, f"{err:.2e}", f"<= {lim:g}" + (", all cases done" if name in (SW1, SW2) else ""), "ok" if ok else "WRONG"))
    if not ok:
        wrong.append(name)

w = max(len(r[0]) for r in rows + checks)
print(f"{'target':<{w}}  {'median':>10}  {'goal':<10}  result")
for r in rows:
    print(f"{r[0]:<{w}}  {r[1]:>10}  {r[2]:<10}  {r[3]}")
print()
print(f"{'result check (vs converged reference)':<{w}}  {'rel. err':>10}  goal")
for c in checks:
    print(f"{c[0]:<{w}}  {c[1]:>10}  {c[2]}  {c[3]}")
ctx = data.get("context", {})
print(f"\n{ctx.get('num_cpus', '?')} CPUs, load average {ctx.get('load_avg', '?')}: timings on a shared machine are indicative")
if wrong:
    print("bench-check: wrong results in " + ", ".join(wrong), file=sys.stderr)
    sys.exit(1)
EOF
