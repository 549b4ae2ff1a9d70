#!/usr/bin/env bash
# Horizon scaling of both MPCs on both QP paths (docs/lmpc.md, docs/nmpc.md): the closed-loop
# case of `mavmpc bench` (bare controller, config/scenarios/step_x.yaml, 1200 ticks) for
# N = 10, 20, 40, 80, 160 over the same 2 s horizon, every (controller, N, path) once per round,
# all pinned to one core, rounds interleaved so that the host's drift hits every case alike.
# Prints a markdown table of the medians over the rounds of each run's per-tick median and p99;
# with CSV=file also writes them as CSV for scripts/plot_scaling.py.
#
#   scripts/bench_scaling.sh [MAVMPC binary]      (env: CORE=1 ROUNDS=3 REPS=200 CSV=)
set -euo pipefail
MAVMPC=${1:-build/release/bin/mavmpc}
CORE=${CORE:-1}
ROUNDS=${ROUNDS:-3}
REPS=${REPS:-200}
out=$(mktemp)
for round in $(seq 1 "$ROUNDS"); do
  for n in 10 20 40 80 160; do
    for ctl in lmpc nmpc; do
      for m in condensed riccati; do
        line=$(taskset -c "$CORE" "$MAVMPC" bench --controller "$ctl" --horizon "$n" \
               --qp-method "$m" --repetitions "$REPS" --scenario config/scenarios/step_x.yaml |
               grep "^closed loop")
        # The closed-loop line's columns, counted from its end.
        echo "$line" | awk -v c="$ctl" -v n="$n" -v m="$m" \
          '{print c, n, m, $(NF-10), $(NF-9), $(NF-6), $(NF-5), $(NF-3), $(NF-2)}' >> "$out"
      done
    done
  done
done
/usr/bin/python3 - "$out" "${CSV:-}" <<'PY'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    c, n, m, *v = line.split()
    rows.setdefault((c, int(n), m), []).append([float(x) for x in v])
print("| controller | N | QP path | tick p50 / p99 [µs] | feedback p50 / p99 [µs] | "
      "preparation p50 / p99 [µs] |")
print("|---|---|---|---|---|---|")
for (c, n, m), vals in sorted(rows.items()):
    med = [statistics.median(col) for col in zip(*vals)]
    print(f"| {c} | {n} | {m} | {med[0]:.1f} / {med[1]:.1f} | {med[2]:.1f} / {med[3]:.1f} | "
          f"{med[4]:.1f} / {med[5]:.1f} |")
if sys.argv[2]:
    with open(sys.argv[2], "w") as f:
        f.write("controller,N,qp_path,tick_p50,tick_p99,feedback_p50,feedback_p99,"
                "preparation_p50,preparation_p99\n")
        for (c, n, m), vals in sorted(rows.items()):
            med = [statistics.median(col) for col in zip(*vals)]
            f.write(",".join([c, str(n), m] + [f"{v:.2f}" for v in med]) + "\n")
PY
rm -f "$out"
