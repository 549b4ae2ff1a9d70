#!/usr/bin/env bash
# Builds the libFuzzer targets of the file loaders (the `fuzz` preset: clang, ASan + UBSan) and
# runs each for a bounded time. Usage:
#
#   scripts/fuzz.sh [seconds-per-target] [target ...]     (default: 60 s, every target)
#
# Targets: vehicle_yaml scenario_yaml trajectory_csv sysid_log mavlink_stream dataflash_log
# ulog_log (see
# fuzz/fuzz_entry.hpp).
# Each run starts from the seeds (fuzz/seeds/<target>/, the shipped config files and test data)
# and the regression corpus (tests/data/fuzz/<target>/), and grows a working corpus under
# build/fuzz/corpus/<target>/ (kept between runs, not committed). An input that crashes, hangs
# (-timeout), allocates too much (-rss_limit_mb / -malloc_limit_mb) or breaks the loader
# contract (fuzz/fuzz_entry.hpp) is minimised and written to tests/data/fuzz/<target>/, where the
# regression test (tests/fuzz_regression/) replays it in every build; the script then exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(vehicle_yaml scenario_yaml trajectory_csv sysid_log mavlink_stream dataflash_log ulog_log)
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: seconds must be a whole number" >&2; exit 2 ;; esac

./scripts/install_deps.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j 2

timeout_s=10   # one input taking longer than this is a hang
rss_mb=2048    # and a process (or one allocation) larger than this is a bug
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

seeds_of() {
  echo "fuzz/seeds/$1"
  case "$1" in
    vehicle_yaml) echo config/vehicles ;;
    scenario_yaml) echo config/scenarios ;;
    trajectory_csv) echo tests/data/trajectory ;;
    sysid_log) echo tests/data/sysid ;;
  esac
  echo "tests/data/fuzz/$1"
}

dict_of() {
  case "$1" in
    *_yaml) echo fuzz/yaml.dict ;;
    mavlink_*) echo fuzz/mavlink.dict ;;
    dataflash_log) echo fuzz/dataflash.dict ;;
    ulog_log) echo fuzz/ulog.dict ;;
    *) echo fuzz/csv.dict ;;
  esac
}

failed=()
for t in "${targets[@]}"; do
  bin="build/fuzz/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz.sh: no target '$t' ($bin)" >&2; exit 2; }
  corpus="build/fuzz/corpus/$t"
  artifacts="build/fuzz/artifacts/$t"
  regression="tests/data/fuzz/$t"
  mkdir -p "$corpus" "$artifacts" "$regression"
  dirs=()
  while read -r d; do [ -d "$d" ] && dirs+=("$d"); done < <(seeds_of "$t")
  echo "== fuzz_$t: ${seconds} s (seeds: ${dirs[*]})"
  start=$(date +%s)
  set +e
  "$bin" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb="$rss_mb" \
    -max_len=8192 -dict="$(dict_of "$t")" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "${dirs[@]}" >"$artifacts/log.txt" 2>&1
  rc=$?
  set -e
  grep -E '^stat::(number_of_executed_units|new_units_added)|^Done ' "$artifacts/log.txt" || true
  echo "   exit $rc after $(($(date +%s) - start)) s; log: $artifacts/log.txt"
  [ "$rc" -eq 0 ] && continue
  failed+=("$t")
  grep -E 'ERROR|SUMMARY|broke its contract|==[0-9]+==' "$artifacts/log.txt" | head -n 20 || true
  for crash in "$artifacts"/crash-* "$artifacts"/timeout-* "$artifacts"/oom-* "$artifacts"/leak-*; do
    [ -f "$crash" ] || continue
    name="$(basename "$crash")"
    minimised="$artifacts/min-$name"
    # Minimising keeps an input that still fails, only smaller; if it cannot, keep the original.
    # A hang's minimisation runs the hang again and again: bounded, so CI's time stays bounded.
    timeout --kill-after=10 120 \
      "$bin" -minimize_crash=1 -max_total_time=60 -timeout="$timeout_s" -rss_limit_mb="$rss_mb" \
      -exact_artifact_path="$minimised" "$crash" >"$artifacts/minimise-$name.txt" 2>&1 || true
    [ -s "$minimised" ] || cp "$crash" "$minimised"
    cp "$minimised" "$regression/$name"
    rm -f "$crash"
    echo "   kept $regression/$name ($(wc -c <"$regression/$name") bytes)"
  done
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: the loaders broke on: ${failed[*]}; the inputs are in tests/data/fuzz/<target>/" >&2
  exit 1
fi
echo "fuzz.sh: no crash, hang or contract violation in ${#targets[@]} target(s) x ${seconds} s"
