#!/usr/bin/env bash
# A real single-node Slurm cluster test of `guideway slurm` (docs/scale-out.md).
#
# Starts its own munged, slurmctld and slurmd with every state, spool, log, pid and socket file in
# a temporary directory (config from tests/slurm/slurm.conf.in, non-default ports), so it cannot
# collide with a system Slurm or munged, and stops exactly those daemons (by the pid files it
# configured) on exit, also on failure or Ctrl-C. Then:
#   1. daemons:      a plain `sbatch --array=1-3 --wrap ...` runs all three tasks;
#   2. slurm array:  `guideway slurm sweeps/slurm-smoke.yaml --tasks 3` is submitted; the merged cube
#                    must equal a local `guideway run -j 2` of the same job, dataset by dataset, bit
#                    for bit (tests/slurm/compare_cubes.py);
#   3. regenerate:   with every part complete the regenerated script submits only the merge; after
#                    one part is deleted it submits an array of just that shard, and the re-merged
#                    cube is again identical;
#   4. kill:         tests/slurm/kill-test.yaml as a 4-task array; shard 1's guideway is SIGKILLed
#                    mid-run, so its task FAILS and the afterok merge is CANCELLED; the regenerated
#                    script submits --array=1 alone, which resumes from the journal, and the merge
#                    equals a local -j 2 run bit for bit;
#   5. must-show:    tests/python/test_scale_out.py (shards in any order, one SIGKILLed and re-run,
#                    merge identical to -j 2; parts of different jobs and incomplete sets refused)
#                    and tests/python/test_slurm_script.py.
# Prints "slurm test: P passed, F failed" and exits non-zero if anything failed.
#
# Needs root (slurmd runs jobs as their user and must be root for that). Installs slurm-wlm and
# munge with apt-get when missing. Usage, after scripts/build.sh:
#   tests/slurm/run_slurm_test.sh
# Environment: GUIDEWAY (binary, default build/release/guideway), SLURM_TEST_TIMEOUT (seconds per
# wait, default 300), SLURM_TEST_KEEP=1 (keep the temporary directory), SLURM_TEST_TASKS (3).
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
GUIDEWAY=${GUIDEWAY:-$ROOT/build/release/guideway}
PY=/usr/bin/python3
TIMEOUT=${SLURM_TEST_TIMEOUT:-300}
TASKS=${SLURM_TEST_TASKS:-3}
JOB=$ROOT/sweeps/slurm-smoke.yaml
PASSED=0
FAILED=0
TMP=""

say() { echo "slurm test: $*"; }
die() { say "error: $*"; exit 2; }

pass() { PASSED=$((PASSED + 1)); say "PASS $*"; }
fail() { FAILED=$((FAILED + 1)); say "FAIL $*"; }

[ "$(id -u)" -eq 0 ] || die "must run as root (slurmd starts jobs as their user)"
[ -x "$GUIDEWAY" ] || die "no guideway binary at $GUIDEWAY (run scripts/build.sh first)"
[ -x "$PY" ] || die "no $PY (Debian python3 with h5py and numpy)"
GUIDEWAY=$(readlink -f "$GUIDEWAY")

# --- packages ---------------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
   ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge with apt-get"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q || die "apt-get update failed"
  apt-get install -y -q --no-install-recommends slurm-wlm munge || die "apt-get install failed"
fi
SLURM_VERSION=$(slurmctld -V 2>/dev/null | head -1)
MUNGE_VERSION=$(munged -V 2>/dev/null | head -1)
say "using $SLURM_VERSION, $MUNGE_VERSION"

# --- cleanup: stop exactly the daemons started here --------------------------------------------
stop_pidfile() {  # name pidfile
  local name=$1 file=$2 pid i
  [ -s "$file" ] || return 0
  pid=$(cat "$file" 2>/dev/null) || return 0
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null
  for i in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  say "$name (pid $pid) did not stop in 10 s: SIGKILL"
  kill -KILL "$pid" 2>/dev/null
  for i in $(seq 1 50); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$TMP" ] && [ -d "$TMP" ]; then
    if [ -s "$TMP/run/slurmctld.pid" ] && kill -0 "$(cat "$TMP/run/slurmctld.pid")" 2>/dev/null; then
      # Cancel what is still queued or running so no slurmstepd outlives its slurmd.
      scancel --full --quiet $(squeue -h -o %A 2>/dev/null | sort -u) 2>/dev/null || true
      for _ in $(seq 1 50); do
        [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
        sleep 0.2
      done
    fi
    stop_pidfile slurmd "$TMP/run/slurmd.pid"
    stop_pidfile slurmctld "$TMP/run/slurmctld.pid"
    stop_pidfile munged "$TMP/munge/munged.pid"
    if [ "$FAILED" -gt 0 ] || [ "$rc" -ne 0 ] || [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then
      say "kept $TMP (logs in $TMP/log, jobs in $TMP/work)"
    else
      rm -rf "$TMP"
    fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- cluster configuration ---------------------------------------------------------------------
TMP=$(mktemp -d /tmp/guideway-slurm.XXXXXX)
chmod 755 "$TMP"  # munged requires every directory above its socket to be searchable by all
mkdir -p "$TMP"/{munge,state,spool,run,log,work}
chmod 755 "$TMP/munge"

NODE=$(hostname -s 2>/dev/null || true)
[[ "$NODE" =~ ^[A-Za-z0-9][A-Za-z0-9_-]*$ ]] || NODE=localhost
CPUS=$(nproc)
MEM_MB=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
read -r CTLD_PORT SLURMD_PORT < <("$PY" -c '
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in ss])')
CONF=$TMP/slurm.conf
sed -e "s|@NODE@|$NODE|g" -e "s|@TMP@|$TMP|g" -e "s|@CTLD_PORT@|$CTLD_PORT|g" \
    -e "s|@SLURMD_PORT@|$SLURMD_PORT|g" -e "s|@CPUS@|$CPUS|g" -e "s|@MEM_MB@|$MEM_MB|g" \
    "$ROOT/tests/slurm/slurm.conf.in" >"$CONF"
grep -q '@[A-Z_]*@' "$CONF" && die "unsubstituted placeholder in $CONF"
export SLURM_CONF=$CONF
say "cluster: node $NODE ($CPUS CPUs, $MEM_MB MB), ports $CTLD_PORT/$SLURMD_PORT, in $TMP"

# --- daemons -----------------------------------------------------------------------------------
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$TMP/munge/munge.key"
SOCK=$TMP/munge/munge.socket
munged --key-file="$TMP/munge/munge.key" --socket="$SOCK" --pid-file="$TMP/munge/munged.pid" \
  --seed-file="$TMP/munge/munged.seed" --log-file="$TMP/log/munged.log" ||
  { cat "$TMP/log/munged.log" 2>/dev/null; die "munged did not start"; }
munge -n -S "$SOCK" | unmunge -S "$SOCK" >/dev/null || die "munge credentials do not round-trip"

slurmctld -f "$CONF" || { tail -20 "$TMP/log/slurmctld.log"; die "slurmctld did not start"; }
slurmd -f "$CONF" || { tail -20 "$TMP/log/slurmd.log"; die "slurmd did not start"; }

wait_idle() {
  local t0=$SECONDS state
  while [ $((SECONDS - t0)) -lt 60 ]; do
    state=$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null | head -1)
    [ "$state" = idle ] && return 0
    sleep 1
  done
  say "node state after 60 s: '${state:-?}'"
  tail -20 "$TMP/log/slurmctld.log" "$TMP/log/slurmd.log"
  return 1
}
wait_idle || die "node $NODE never became idle"
say "node $NODE idle"

# Job state from the controller (no accounting database here, so no sacct).
job_state() { scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' ' | sed 's/ $//'; }

# Waits until every task of job $1 has left PENDING/RUNNING; prints the final state(s).
wait_job() {
  local id=$1 t0=$SECONDS s
  while [ $((SECONDS - t0)) -lt "$TIMEOUT" ]; do
    s=$(job_state "$id")
    case " $s " in
      *" PENDING "* | *" RUNNING "* | *" CONFIGURING "* | *" COMPLETING "* | "  ") sleep 1 ;;
      *) echo "$s"; return 0 ;;
    esac
  done
  echo "TIMEOUT(${s:-unknown})"
  return 1
}

# --- 1. the cluster runs a plain job array -----------------------------------------------------
cd "$TMP/work"
id=$(sbatch --parsable --array=1-3 --output="$TMP/work/plain-%a.out" \
  --wrap 'echo "task $SLURM_ARRAY_TASK_ID of array $SLURM_ARRAY_JOB_ID"')
id=${id%%;*}
st=$(wait_job "$id")
if [ "$st" = COMPLETED ] && [ "$(cat "$TMP"/work/plain-{1,2,3}.out 2>/dev/null | grep -c '^task [123] of array')" = 3 ]; then
  pass "plain sbatch --array=1-3 (job $id): 3 tasks COMPLETED"
else
  fail "plain sbatch --array=1-3 (job $id): state '$st'"
  tail -20 "$TMP/log/slurmd.log"
fi

# --- 2. guideway slurm: shard array + afterok merge == local -j 2 -------------------------------
LOCAL=$TMP/work/local.h5
OUT=$TMP/work/results/slurm-smoke.h5
"$GUIDEWAY" run "$JOB" -j 2 --quiet -o "$LOCAL"
rc=$?
[ "$rc" -le 1 ] || fail "local guideway run -j 2 exited $rc"

# Submits a generated script (`submit SCRIPT`, or `submit -- COMMAND...` for guideway slurm
# --submit); sets ARRAY_ID (may be empty) and MERGE_ID from the lines the script prints.
submit() {
  local log
  if [ "$1" = -- ]; then shift; log=$("$@" 2>&1); else log=$(bash "$1" 2>&1); fi
  local rc=$?
  echo "$log" | sed 's/^/    /'
  ARRAY_ID=$(echo "$log" | sed -n 's/^guideway slurm: shard array job \([0-9]*\).*/\1/p')
  MERGE_ID=$(echo "$log" | sed -n 's/^guideway slurm: merge job \([0-9]*\).*/\1/p')
  [ "$rc" -eq 0 ] && [ -n "$MERGE_ID" ]
}

check_merged() {  # label
  local label=$1 st_a="" st_m
  [ -n "$ARRAY_ID" ] && st_a=$(wait_job "$ARRAY_ID")
  st_m=$(wait_job "$MERGE_ID")
  if [ -n "$ARRAY_ID" ] && [ "$st_a" != COMPLETED ]; then
    fail "$label: shard array $ARRAY_ID ended '$st_a'"
    tail -n 20 "$TMP"/work/results/slurm-logs/*shard* 2>/dev/null
    return
  fi
  if [ "$st_m" != COMPLETED ]; then
    fail "$label: merge job $MERGE_ID ended '$st_m'"
    tail -n 20 "$TMP"/work/results/slurm-logs/*merge* 2>/dev/null
    return
  fi
  if "$PY" "$ROOT/tests/slurm/compare_cubes.py" "$OUT" "$LOCAL"; then
    pass "$label: merged cube (array ${ARRAY_ID:-none}, merge $MERGE_ID) equals the local -j 2 cube"
  else
    fail "$label: merged cube differs from the local -j 2 cube"
  fi
}

if "$GUIDEWAY" slurm "$JOB" --tasks "$TASKS" --cpus-per-task 1 --partition debug --time 10 \
     --script "$TMP/work/submit.sh"; then
  rm -f "$OUT"
  if submit "$TMP/work/submit.sh"; then
    check_merged "guideway slurm --tasks $TASKS"
  else
    fail "submitting $TMP/work/submit.sh"
  fi
else
  fail "guideway slurm exited non-zero"
fi

# --- 3. regeneration lists only unfinished shards ----------------------------------------------
"$GUIDEWAY" slurm "$JOB" --tasks "$TASKS" --cpus-per-task 1 --partition debug --time 10 \
  --script "$TMP/work/again.sh" 2>/dev/null
if grep -q -- '--array=' "$TMP/work/again.sh"; then
  fail "regenerated script with every part complete still submits an array: $(grep -o -- '--array=[^ ]*' "$TMP/work/again.sh")"
elif rm -f "$OUT" && submit "$TMP/work/again.sh"; then
  check_merged "regenerated, all parts complete (merge only)"
else
  fail "submitting $TMP/work/again.sh"
fi

# This time generate and submit in one step (--submit).
LOST=2
rm -f "$TMP/work/results/slurm-smoke.part-$LOST-of-$TASKS.h5"* "$OUT"
if submit -- "$GUIDEWAY" slurm "$JOB" --tasks "$TASKS" --cpus-per-task 1 --partition debug \
     --time 10 --script "$TMP/work/rerun.sh" --submit; then
  spec=$(grep -o -- '--array=[^ ]*' "$TMP/work/rerun.sh")
  if [ "$spec" != "--array=$LOST" ]; then
    fail "after deleting part $LOST the regenerated script has '${spec:-no array}', expected --array=$LOST"
  fi
  check_merged "guideway slurm --submit after losing part $LOST ($spec)"
else
  fail "guideway slurm --submit"
fi

# --- 4. an array task SIGKILLed mid-run: merge cancelled, regenerate, resume, identical ---------
KJOB=$ROOT/tests/slurm/kill-test.yaml
KDIR=$TMP/work/kill
KN=4
mkdir -p "$KDIR"
cd "$KDIR"
OUT=$KDIR/results/kill-test.h5
LOCAL=$KDIR/local.h5
KPART=$KDIR/results/kill-test.part-1-of-$KN.h5
"$GUIDEWAY" slurm "$KJOB" --tasks "$KN" --cpus-per-task 1 --partition debug --time 10 \
  --script "$KDIR/submit.sh" 2>/dev/null
if submit "$KDIR/submit.sh"; then
  # Wait for shard 1 to have journaled some cases, then SIGKILL its guideway process (the pid in
  # its lock file) as a node crash would: the array task fails, so the afterok merge is cancelled.
  killed=""
  t0=$SECONDS
  while [ $((SECONDS - t0)) -lt "$TIMEOUT" ]; do
    if [ -f "$KPART.journal" ] && [ "$(stat -c %s "$KPART.journal")" -ge 20000 ] && [ -s "$KPART.lock" ]; then
      pid=$(tr -dc '0-9' <"$KPART.lock")
      if [ -n "$pid" ] && [ "$(cat /proc/"$pid"/comm 2>/dev/null)" = guideway ]; then
        kill -KILL "$pid" && killed=$pid
      fi
      break
    fi
    sleep 0.02
  done
  st_a=$(wait_job "$ARRAY_ID")
  st_m=$(wait_job "$MERGE_ID")
  counts=$("$GUIDEWAY" status "$KPART" 2>&1 | head -1)
  if [ -z "$killed" ]; then
    fail "shard 1/$KN of array $ARRAY_ID could not be killed mid-run (state '$st_a')"
  elif [ "$st_m" != CANCELLED ] || [[ " $st_a " != *" FAILED "* ]] || [[ "$counts" != *" pending"* ]] ||
       [[ "$counts" == *" 0 pending"* ]]; then
    fail "after SIGKILL of shard 1 (pid $killed): array '$st_a', merge '$st_m', part: $counts"
  else
    pass "SIGKILL of shard 1/$KN (pid $killed) mid-run: array '$st_a', merge $MERGE_ID $st_m; $counts"
    "$GUIDEWAY" slurm "$KJOB" --tasks "$KN" --cpus-per-task 1 --partition debug --time 10 \
      --script "$KDIR/rerun.sh" 2>/dev/null
    spec=$(grep -o -- '--array=[^ ]*' "$KDIR/rerun.sh")
    "$GUIDEWAY" run "$KJOB" -j 2 --quiet -o "$LOCAL" 2>/dev/null
    if [ "$spec" != "--array=1" ]; then
      fail "regenerated after the kill: '${spec:-no array}', expected --array=1"
    elif submit "$KDIR/rerun.sh"; then
      check_merged "killed shard resubmitted alone ($spec) and resumed"
      grep -h "computed now" "$KDIR"/results/slurm-logs/kill-test-shard-1-of-$KN-"$ARRAY_ID".out 2>/dev/null |
        sed 's/^/    resumed: /'
    else
      fail "submitting $KDIR/rerun.sh"
    fi
  fi
else
  fail "submitting $KDIR/submit.sh"
fi
cd "$TMP/work"

# --- 5. the issue's must-show, without Slurm (pytest) -------------------------------------------
# scripts/test.sh has just run these with the rest of tests/python and sets
# GUIDEWAY_SCALE_OUT_PYTEST_DONE=1; run on its own, the script runs them itself.
if [ "${GUIDEWAY_SCALE_OUT_PYTEST_DONE:-0}" = 1 ]; then
  say "pytest test_scale_out.py test_slurm_script.py: already run by scripts/test.sh"
elif GUIDEWAY_BINARY="$GUIDEWAY" "$PY" -m pytest -q -p no:cacheprovider \
     "$ROOT/tests/python/test_scale_out.py" "$ROOT/tests/python/test_slurm_script.py"; then
  pass "pytest test_scale_out.py test_slurm_script.py"
else
  fail "pytest test_scale_out.py test_slurm_script.py"
fi

say "$PASSED passed, $FAILED failed ($SLURM_VERSION)"
[ "$FAILED" -eq 0 ]
