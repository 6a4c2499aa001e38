#!/usr/bin/env bash
# Bounded libFuzzer run of each harness in fuzz/ (fuzz preset: Debian clang, ASan + UBSan,
# build/fuzz), SECONDS each (default 60), starting from a copy of the seed corpus fuzz/corpus/<name>
# (the tree is not modified). A finding is written to build/fuzz/findings/ and fails the run: keep
# it as fuzz/regressions/<name>/<file> (replayed by tests/unit/test_fuzz_regressions.cpp).
# Usage: scripts/fuzz-run.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
case "$SECONDS_EACH" in ''|*[!0-9]*) echo "fuzz-run: SECONDS must be a whole number, got '$SECONDS_EACH'" >&2; exit 2 ;; esac
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
mkdir -p build/fuzz/findings
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for name in job journal; do
  work=build/fuzz/corpus-$name
  rm -rf "$work"
  mkdir -p "$work"
  cp fuzz/corpus/$name/* "$work"/
  [ -d fuzz/regressions/$name ] && find fuzz/regressions/$name -maxdepth 1 -type f ! -name '.*' -exec cp {} "$work"/ \;
  echo "fuzz-run: fuzz_$name for $SECONDS_EACH s"
  if ! build/fuzz/fuzz_$name "$work" -max_total_time="$SECONDS_EACH" -max_len=8192 -rss_limit_mb=1024 \
       -timeout=10 -print_final_stats=1 -artifact_prefix=build/fuzz/findings/$name- \
       >build/fuzz/fuzz_$name.log 2>&1; then
    status=1
    echo "fuzz-run: fuzz_$name found a problem:" >&2
    grep -E 'ERROR|fuzz_(job|journal):|SUMMARY|Test unit written' build/fuzz/fuzz_$name.log | head -8 >&2
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' build/fuzz/fuzz_$name.log | tr '\n' ' '
  echo
done
exit $status
