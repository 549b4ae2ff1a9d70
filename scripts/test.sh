#!/usr/bin/env bash
# Installs what is missing, builds mavmpc (release, warnings as errors) and runs the whole test
# suite through CTest; then builds and runs the whole suite again under AddressSanitizer and
# UndefinedBehaviorSanitizer (the `sanitize` preset), and runs each loader fuzzer for a short
# bounded time (scripts/fuzz.sh; MAVMPC_FUZZ_SECONDS per target, default 20). This is the
# README's second command, and what CI runs. Each stage prints its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."

stage_start=0
stage() {
  stage_start=$(date +%s)
  echo "== test.sh: $1"
}
stage_done() { echo "== test.sh: $1 took $(($(date +%s) - stage_start)) s"; }

./scripts/install_deps.sh

stage "node-mavlink for the MAVLink cross-check (npm ci, pinned by package-lock.json)"
(cd tests/mavlink/node && npm ci --no-audit --no-fund --loglevel=error)
stage_done "npm ci"

stage "release build (ci preset, -Werror)"
cmake --preset ci
cmake --build --preset ci -j "$(nproc)"
stage_done "ci build"
stage "test suite (ci)"
ctest --preset ci
stage_done "ci tests"

stage "sanitizer build (sanitize preset: ASan + UBSan)"
cmake --preset sanitize
cmake --build --preset sanitize -j "$(nproc)"
stage_done "sanitize build"
stage "test suite under ASan + UBSan"
ctest --preset sanitize
stage_done "sanitize tests"

stage "fuzzers (${MAVMPC_FUZZ_SECONDS:-20} s per loader)"
./scripts/fuzz.sh "${MAVMPC_FUZZ_SECONDS:-20}"
stage_done "fuzz build and runs"
