#!/usr/bin/env bash
# Installs what is missing, builds mavmpc (release, warnings as errors) and runs the whole test
# suite through CTest. This is the README's second command, and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset ci
cmake --build --preset ci -j "$(nproc)"
ctest --preset ci
