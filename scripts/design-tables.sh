#!/usr/bin/env bash
# The main job: installs the build packages that are missing, builds the guideway program only
# (no tests, no benchmarks: its own build tree build/main), runs the report's design-table sweeps
# (Tables 5.2-5.4 at 150 mph and 5.5-5.7 at 300 mph: 108 designs on the built-in defaults -
# twin I-beam concrete spans, the dot-tlv-1975 comfort specification) and prints the tables.
# Re-running resumes: finished designs are not recomputed. docs/first-run.md has the timings.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --build
cmake -S . -B build/main -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DGUIDEWAY_BUILD_TESTS=OFF -DGUIDEWAY_BUILD_BENCH=OFF >/dev/null
cmake --build build/main --target guideway -j "$(nproc)"
G=build/main/guideway
for job in tables-5-2-to-5-4 tables-5-5-to-5-7; do
  "$G" run "sweeps/$job.yaml"
done
for job in tables-5-2-to-5-4 tables-5-5-to-5-7; do
  echo
  echo "## $(sed -n 's/^description: //p' "sweeps/$job.yaml")"
  echo
  "$G" table "results/$job.h5"
done
