#!/bin/bash
# End-to-end checks on the mavmpc program: locked output directories, outputs that
# are whole or absent, SIGINT/SIGTERM, strict command-line values, error texts that point the
# right way, shipped configs found from any working directory, exit codes.
# Usage: robustness_test.sh <mavmpc> <source dir> <work dir>. Takes about 20 s.
set -u
MAVMPC=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$SRC" || exit 1
STEP=config/scenarios/step_x.yaml
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect RC TEXT CMD...: runs CMD, checks its exit status and that its output holds TEXT.
expect() {
  local rc_expected=$1 text=$2
  shift 2
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" != "$rc_expected" ]; then
    fail "exit $rc (expected $rc_expected): $*"$'\n'"$out"
  elif [[ "$out" != *"$text"* ]]; then
    fail "output lacks '$text': $*"$'\n'"$out"
  fi
}

# Every row of a log has the header's column count.
check_columns() {
  local bad
  bad=$(awk -F, 'NR == 1 { n = NF } NF != n { print NR": "NF" of "n; exit }' "$1")
  [ -z "$bad" ] || fail "$1: row $bad columns"
}

# 1. An output directory held by another process is refused, naming it and the holder.
mkdir -p "$WORK/locked"
flock -x "$WORK/locked/.mavmpc.lock" sleep 5 &
holder=$!
sleep 0.5
expect 2 "$WORK/locked: output directory is in use" \
  "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/locked"
[ -e "$WORK/locked/log.csv" ] && fail "the refused run wrote log.csv"
kill $holder 2>/dev/null
wait $holder 2>/dev/null
# Two real runs at once: one wins, the other is refused naming the holder's pid and seed.
"$MAVMPC" run --scenario $STEP --controller nmpc --out "$WORK/two" --seed 1 --duration 600 \
  --quiet >"$WORK/two_first.txt" 2>&1 &
first=$!
sleep 1
expect 2 "(mavmpc run --scenario $STEP --controller nmpc seed 1" \
  "$MAVMPC" run --scenario $STEP --controller nmpc --out "$WORK/two" --seed 2
kill -INT $first
wait $first
rc=$?
# 2. SIGINT: the run stops at the next tick, writes what was flown, marked incomplete, exit 130.
[ $rc = 130 ] || fail "SIGINT: exit $rc, expected 130"$'\n'"$(cat "$WORK/two_first.txt")"
grep -q '"complete": false' "$WORK/two/results.json" || fail "SIGINT: results.json not incomplete"
grep -q '"stop_reason": "SIGINT: stopped' "$WORK/two/results.json" ||
  fail "SIGINT: no stop reason"$'\n'"$(cat "$WORK/two/results.json")"
grep -q '"seed": 1,' "$WORK/two/results.json" || fail "results.json is not the first run's"
check_columns "$WORK/two/log.csv"

# 2. A run killed outright (SIGKILL, nothing can be written) into a directory of an earlier run
# leaves no results.json beside a new log: results.json is removed first and written last, and
# log.csv is the old whole file or the new whole file.
"$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/killed" --quiet || fail "run failed"
"$MAVMPC" run --scenario $STEP --controller nmpc --out "$WORK/killed" --duration 600 --quiet &
victim=$!
sleep 1.5
kill -KILL $victim
wait $victim 2>/dev/null
[ -e "$WORK/killed/results.json" ] && fail "a killed run left the earlier results.json"
check_columns "$WORK/killed/log.csv"
ls -A "$WORK/killed" | grep -q '\.tmp\.' || true  # a temporary may remain; the next run clears it
"$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/killed" --quiet || fail "rerun failed"
ls -A "$WORK/killed" | grep -q '\.tmp\.' && fail "the next run left the killed run's temporary"

# SIGTERM while the files are written (the temporary log.csv is there): they are finished first,
# the run is whole, and the program says so (exit 143). A write too fast to catch skips this.
"$MAVMPC" run --scenario config/scenarios/hover_no_wind.yaml --controller pid --duration 300 \
  --out "$WORK/term_write" --quiet >"$WORK/term_write.txt" 2>&1 &
writer=$!
caught=0
while kill -0 $writer 2>/dev/null; do
  if compgen -G "$WORK/term_write/.log.csv.tmp.*" >/dev/null; then
    kill -TERM $writer
    caught=1
    break
  fi
done
wait $writer
rc=$?
if [ $caught = 1 ]; then
  [ $rc = 143 ] || fail "SIGTERM while writing: exit $rc, expected 143"
  grep -q "SIGTERM received while writing the outputs: the run was complete" \
    "$WORK/term_write.txt" || fail "SIGTERM while writing: not said"$'\n'"$(cat "$WORK/term_write.txt")"
  grep -q '"complete": true' "$WORK/term_write/results.json" ||
    fail "SIGTERM while writing: results.json missing or incomplete"
  [ "$(wc -l <"$WORK/term_write/log.csv")" = 30001 ] || fail "SIGTERM while writing: log.csv cut"
else
  echo "note: the write phase was too short to signal; SIGTERM-while-writing not checked"
fi

# 7. Command-line values are checked like the YAML keys.
for bad in "--seed -1" "--seed 4294967296" "--seed 99999999999999999999" "--seed 1.5"; do
  # shellcheck disable=SC2086
  expect 2 "--seed = '${bad#--seed }': must be a whole number in [0, 2147483647]" \
    "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" $bad
done
expect 2 "--duration = '0': must be in (0, 1000000]" \
  "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" --duration 0
expect 2 "--duration = '-5': must be in (0, 1000000]" \
  "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" --duration -5
expect 2 "--duration = 'nan': must be finite" \
  "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" --duration nan
expect 2 "--duration = '1e-9': must be at least one control tick (0.01 s at 100 Hz)" \
  "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" --duration 1e-9
expect 0 "step_x" "$MAVMPC" run --scenario $STEP --controller pid --out "$WORK/x" --duration 0.01
expect 2 "unknown command 'flyy'; the commands are: run, " "$MAVMPC" flyy
# Command-line parse errors exit 2 (bad input) like every other, not CLI11's own codes.
expect 2 "--controller is required" "$MAVMPC" run --scenario $STEP --out "$WORK/x"
expect 2 "The following argument was not expected: --bogus" "$MAVMPC" run --scenario $STEP \
  --controller pid --out "$WORK/x" --bogus
expect 2 "--jobs" "$MAVMPC" compare --out "$WORK/x" --jobs 0
expect 2 "--keep-logs" "$MAVMPC" compare --out "$WORK/x" --keep-logs some
expect 0 "Usage" "$MAVMPC" run --help

# 8. A symlink loop is reported with its reason, not "File does not exist".
ln -sf "$WORK/loop_b.yaml" "$WORK/loop_a.yaml"
ln -sf "$WORK/loop_a.yaml" "$WORK/loop_b.yaml"
expect 2 "loop_a.yaml: cannot open file: Too many levels of symbolic links" \
  "$MAVMPC" run --scenario "$WORK/loop_a.yaml" --controller pid --out "$WORK/x"
expect 2 "nothere.yaml: cannot open file: No such file or directory" \
  "$MAVMPC" run --scenario "$WORK/nothere.yaml" --controller pid --out "$WORK/x"
# 8. bench and compare find the shipped configs from any working directory.
(cd "$WORK" && expect 0 "update() wall time" "$MAVMPC" bench --controller pid --repetitions 10)
mkdir -p "$WORK/cmp/plots"
echo stale >"$WORK/cmp/report.md"
echo stale >"$WORK/cmp/plots/old.png"
echo "written by mavmpc compare" >"$WORK/cmp/plots/.mavmpc-output"  # an earlier compare's
echo mine >"$WORK/cmp/notes.txt"
# compare clears its own earlier outputs first (a killed compare leaves no stale report.md).
(cd "$WORK" && timeout -s KILL 1 "$MAVMPC" compare --quick --controllers pid nmpc --no-plots \
  --jobs 1 --out cmp >/dev/null 2>&1)
grep -qs stale "$WORK/cmp/report.md" && fail "compare killed early left the earlier report.md"
[ -e "$WORK/cmp/plots/old.png" ] && fail "compare left the earlier plots"
[ -e "$WORK/cmp/notes.txt" ] || fail "compare removed a file it does not write"
(cd "$WORK" && expect 0 "report: " "$MAVMPC" compare --quick --controllers pid --no-plots \
  --jobs 2 --out cmp)
[ -e "$WORK/cmp/report.md" ] || fail "compare wrote no report.md"

# compare removes only folders it can prove it wrote (their .mavmpc-output marker): a user's
# runs/ is refused, exit 2, and nothing in --out is touched (compare --faults too).
mkdir -p "$WORK/mine/runs"
echo precious >"$WORK/mine/runs/my_precious.txt"
echo mine >"$WORK/mine/report.md"
expect 2 "$WORK/mine/runs: not removed: this folder holds files but no .mavmpc-output marker" \
  "$MAVMPC" compare --quick --controllers pid --no-plots --no-sweeps --out "$WORK/mine"
expect 2 "$WORK/mine/runs: not removed" \
  "$MAVMPC" compare --faults --controllers pid --out "$WORK/mine"
grep -qs precious "$WORK/mine/runs/my_precious.txt" || fail "compare deleted the user's runs/"
grep -qs mine "$WORK/mine/report.md" || fail "a refused compare removed report.md"
[ -e "$WORK/mine/.mavmpc.lock" ] && fail "a refused compare left its lock file"

# A refused command leaves no trace: no directory, plots/, runs/ or lock file.
expect 2 "--controllers: unknown controller 'foo': allowed: pid, lmpc, nmpc" \
  "$MAVMPC" compare --quick --controllers foo --out "$WORK/refused_cmp"
[ -e "$WORK/refused_cmp" ] && fail "compare --controllers foo left $(ls -A "$WORK/refused_cmp")"
expect 2 "" "$MAVMPC" fly --scenario $STEP --controller pid --mavlink bogus://x --out \
  "$WORK/refused_fly"
[ -e "$WORK/refused_fly" ] && fail "fly with a bad URL left $(ls -A "$WORK/refused_fly")"
mkdir -p "$WORK/refused_sim"
expect 2 "" "$MAVMPC" sim --scenario $STEP --mavlink bogus://x --out "$WORK/refused_sim"
[ -n "$(ls -A "$WORK/refused_sim")" ] && fail "sim with a bad URL left $(ls -A "$WORK/refused_sim")"

# 8. The docs use paths relative to the repository and the loader's section names.
grep -rn "/work/" docs README.md && fail "a doc uses an absolute checkout path"
grep -n '^`sim:`\|^sim:' docs/simulator.md && fail "docs/simulator.md calls the section sim:"

# 11. A reference the vehicle cannot fly: the summary says so and the exit status is 3.
expect 3 "events: reference limited on" \
  "$MAVMPC" run --scenario config/faults/reference_infeasible.yaml --controller lmpc \
  --out "$WORK/limited"

# 12. fly's and sim's real-time options: a value out of range, and a system that refuses (no
# CAP_SYS_NICE, RLIMIT_RTPRIO 0: root gives the capability up with setpriv), exit 2 naming what
# is missing, before anything is opened or flown.
FLY_RT=("$MAVMPC" fly --scenario $STEP --controller pid --mavlink udpin://127.0.0.1:14999
        --out "$WORK/rt" --heartbeat-timeout 1)
expect 2 "'--realtime-priority' = 0: must be in [1, 99]" "${FLY_RT[@]}" --realtime-priority 0
expect 2 "--cpu 1000: not a CPU this process may run on" "${FLY_RT[@]}" --cpu 1000
DROP=()
[ "$(id -u)" = 0 ] && DROP=(setpriv --inh-caps=-sys_nice,-ipc_lock --bounding-set=-sys_nice,-ipc_lock)
expect 2 "SCHED_FIFO needs CAP_SYS_NICE or an RLIMIT_RTPRIO" \
  bash -c 'ulimit -r 0; exec "$@"' rt "${DROP[@]}" "${FLY_RT[@]}" --realtime-priority 10
# (AddressSanitizer makes mlockall a no-op that succeeds: nothing to refuse in that build.)
if ! grep -qa __asan_init "$MAVMPC"; then
  expect 2 "locking all memory needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK" \
    bash -c 'ulimit -l 0; exec "$@"' rt "${DROP[@]}" "${FLY_RT[@]}" --lock-memory
fi
expect 2 "SCHED_FIFO needs CAP_SYS_NICE" \
  bash -c 'ulimit -r 0; exec "$@"' rt "${DROP[@]}" "$MAVMPC" sim --scenario $STEP \
  --mavlink udpout://127.0.0.1:14999 --realtime-priority 10
[ -e "$WORK/rt" ] && fail "a refused real-time set-up still opened the output directory"

if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all robustness checks passed"
