#!/usr/bin/env bash
# The README's first command: installs what is missing, builds mavmpc in release mode and runs
# the main job: every shipped paper scenario with every available controller. Results land in
# out/quickstart/<scenario>-<controller>/ (log.csv, results.json).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target mavmpc_cli
out=out/quickstart
mkdir -p "$out"
for scenario in hover_no_wind hover_wind step_x aggressive_wind; do
  for controller in pid; do
    echo "== $scenario with $controller"
    ./build/release/bin/mavmpc run --scenario "config/scenarios/$scenario.yaml" \
      --controller "$controller" --out "$out/$scenario-$controller"
  done
done
echo "Results are in $out/ (one folder per run: log.csv and results.json)."
