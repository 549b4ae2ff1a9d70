#!/usr/bin/env bash
# The README's first command: installs what is missing, builds mavmpc in release mode and runs
# its main job, the paper's comparison (mavmpc compare): every experiment of section 7 for the
# linear MPC, the nonlinear MPC and the PID baseline over 10 seeds. Pass --quick for one seed.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target mavmpc_cli
./build/release/bin/mavmpc compare --out out/compare "$@"
echo
echo "The report is out/compare/report.md (plots in out/compare/plots/, per-run logs in out/compare/runs/)."
