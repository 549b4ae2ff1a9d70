#!/bin/bash
# End-to-end checks of issue #16 on the mavmpc program: locked output directories, outputs that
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

# 8. The docs use paths relative to the repository and the loader's section names.
grep -rn "/work/" docs README.md && fail "a doc uses an absolute checkout path"
grep -n '^`sim:`\|^sim:' docs/simulator.md && fail "docs/simulator.md calls the section sim:"

# 11. A reference the vehicle cannot fly: the summary says so and the exit status is 3.
expect 3 "events: reference limited on" \
  "$MAVMPC" run --scenario config/faults/reference_infeasible.yaml --controller lmpc \
  --out "$WORK/limited"

if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all robustness checks passed"
