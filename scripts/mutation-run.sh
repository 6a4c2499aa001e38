#!/usr/bin/env bash
# Mutation run (issue 12, item 10): applies each one-line mutation of scripts/mutations.txt to a
# scratch copy of the tree, rebuilds the unit tests there (build/mutation/build), runs them, and
# prints a table mutant x killed-by. Exit 0 only if every mutant is killed (some test fails) and
# the unmutated copy passes; exit 1 if a mutant survives or a mutation is stale.
# The working tree is never modified: mutations are applied to build/mutation/src only.
# Usage: scripts/mutation-run.sh [--list FILE] [--only NAME]...   (about 1 minute per mutant)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
LIST=scripts/mutations.txt
ONLY=()
while [ $# -gt 0 ]; do
  case "$1" in
    --list) LIST=$2; shift 2 ;;
    --only) ONLY+=("$2"); shift 2 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) echo "mutation-run: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -f "$LIST" ] || { echo "mutation-run: no mutation list '$LIST'" >&2; exit 2; }
LIST=$(realpath "$LIST")

WORK=$ROOT/build/mutation
SRC=$WORK/src
BLD=$WORK/build
mkdir -p "$WORK"
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work}

# Scratch copy of the tracked and untracked (not ignored) files, without build/.
rm -rf "$SRC"
mkdir -p "$SRC"
git ls-files -z --cached --others --exclude-standard | grep -zv '^build/' |
  while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done |
  tar --null -T - -cf - | tar -xf - -C "$SRC"

cmake -S "$SRC" -B "$BLD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGUIDEWAY_BUILD_BENCH=OFF >/dev/null
build_tests() { cmake --build "$BLD" --target guideway_tests -j2 >"$WORK/build.log" 2>&1; }
run_tests() {  # prints the failed test names, one a line; status 0 = all passed
  local out=$WORK/tests.log
  if timeout 600 "$BLD/guideway_tests" --gtest_brief=1 >"$out" 2>&1; then return 0; fi
  grep -E '^\[  FAILED  \] [A-Za-z0-9_/.]+' "$out" | sed -E 's/^\[  FAILED  \] ([^ ,]+).*/\1/' | sort -u
  grep -q '^\[  FAILED  \]' "$out" || echo "(crash/timeout: $(tail -1 "$out" | cut -c1-60))"
  return 1
}

echo "mutation-run: baseline build of the unmutated copy"
build_tests || { echo "mutation-run: the unmutated copy does not build (see $WORK/build.log)" >&2; exit 1; }
if ! run_tests >/dev/null; then
  echo "mutation-run: the unmutated suite fails (see $WORK/tests.log); fix that first" >&2
  exit 1
fi

# Parse the list: name, file, from, to (one mutation per block).
mapfile -t BLOCKS < <(/usr/bin/python3 - "$LIST" <<'EOF'
import sys
block = {}
def emit():
    if block:
        for key in ("name", "file", "from", "to"):
            if key not in block:
                sys.exit(f"mutation-run: block {block.get('name', '?')} has no '{key}:'")
        print("\x1f".join(block[k] for k in ("name", "file", "from", "to")))
for line in open(sys.argv[1], encoding="utf-8"):
    line = line.rstrip("\n")
    if line.startswith("#"):
        continue
    if not line.strip():
        emit(); block = {}
        continue
    key, _, value = line.partition(":")
    block[key.strip()] = value.strip()
emit()
EOF
)

apply_mutation() {  # file from to: exact, unique substring replacement in the scratch copy
  /usr/bin/python3 - "$SRC/$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1:]
text = open(path, encoding="utf-8").read()
if text.count(old) != 1:
    sys.exit(3)
open(path, "w", encoding="utf-8").write(text.replace(old, new))
EOF
}

declare -a ROWS
survivors=0
stale=0
total=0
start=$(date +%s)
for b in "${BLOCKS[@]}"; do
  IFS=$'\x1f' read -r name file from to <<<"$b"
  if [ ${#ONLY[@]} -gt 0 ] && [[ ! " ${ONLY[*]} " == *" $name "* ]]; then continue; fi
  total=$((total + 1))
  t0=$(date +%s)
  cp "$ROOT/$file" "$SRC/$file"
  if ! apply_mutation "$file" "$from" "$to"; then
    ROWS+=("$(printf '%-36s %-8s %s' "$name" "STALE" "'$from' not found exactly once in $file")")
    stale=$((stale + 1))
    continue
  fi
  if ! build_tests; then
    ROWS+=("$(printf '%-36s %-8s %s' "$name" "killed" "(does not compile)")")
  elif failed=$(run_tests); then
    ROWS+=("$(printf '%-36s %-8s %s' "$name" "SURVIVED" "-")")
    survivors=$((survivors + 1))
  else
    n=$(wc -l <<<"$failed")
    first=$(head -3 <<<"$failed" | paste -sd' ' -)
    [ "$n" -gt 3 ] && first="$first (+$((n - 3)) more)"
    ROWS+=("$(printf '%-36s %-8s %s' "$name" "killed" "$first")")
  fi
  cp "$ROOT/$file" "$SRC/$file"
  echo "mutation-run: $name done in $(( $(date +%s) - t0 )) s"
done
# Leave the scratch build matching the tree again (so a later run starts from a clean copy).
build_tests || true

echo
printf '%-36s %-8s %s\n' "mutant" "result" "killed by (failing tests)"
printf '%s\n' "${ROWS[@]}"
echo
echo "mutation-run: $total mutants, $((total - survivors - stale)) killed, $survivors survived," \
     "$stale stale, $(( $(date +%s) - start )) s"
[ "$survivors" -eq 0 ] && [ "$stale" -eq 0 ]
