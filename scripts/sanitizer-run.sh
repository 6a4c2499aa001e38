#!/usr/bin/env bash
# The whole unit suite under AddressSanitizer + UndefinedBehaviorSanitizer (asan preset, GCC,
# build/asan): any sanitizer report fails the test that triggered it (UBSan does not recover;
# ASan aborts). The CLI the tests spawn is built with the same sanitizers. docs/reliability.md.
# Usage: scripts/sanitizer-run.sh [ctest arguments, e.g. -R Journal]
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work}
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export GUIDEWAY_BINARY="$PWD/build/asan/guideway"  # the tests that spawn the CLI use the ASan one
start=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan -j2 "$@"
echo "sanitizer-run: unit suite clean under ASan + UBSan in $(( $(date +%s) - start )) s"
