#!/usr/bin/env bash
# Installs what is missing, builds mavmpc (release, warnings as errors) and runs the whole test
# suite through CTest; then builds and runs the whole suite again under AddressSanitizer and
# UndefinedBehaviorSanitizer (the `sanitize` preset), and runs each loader fuzzer for a short
# bounded time (scripts/fuzz.sh; MAVMPC_FUZZ_SECONDS per target, default 20). Between the two, the
# Python package as a user gets it: `pip wheel`, installed into a fresh venv, its first run and
# the Python tests against that install. This is the README's second command, and what CI runs.
# Each stage prints its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

stage_start=0
stage() {
  stage_start=$(date +%s)
  echo "== test.sh: $1"
}
stage_done() { echo "== test.sh: $1 took $(($(date +%s) - stage_start)) s"; }

./scripts/install_deps.sh
# Every build through ccache: the wheel's build then reuses the ci build's objects.
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi

stage "format check (clang-format --dry-run --Werror on every tracked C++ file, .clang-format)"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git ls-files -z '*.cpp' '*.hpp' '*.h'
else  # a copy without git: the same folders
  find apps bench fuzz include python/src src tests -name '*.[ch]pp' -print0
fi | xargs -0 clang-format --dry-run --Werror
stage_done "format check"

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
# The ArduCopter SITL suite skips itself where the binary is absent (a user's clone); where it is
# present (CI, developer machines) it must have run and passed.
if [ -x ../shared/sitl/arducopter ]; then
  for summary in build/ci/sitl/summary.json build/ci/sitl_sysid/summary.json; do
    python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); sys.exit(0 if s["ran"] and s["passed"] else 1)' "$summary" \
      || { echo "test.sh: ../shared/sitl/arducopter is here but a SITL suite did not run and pass ($summary)" >&2; exit 1; }
  done
fi

stage "Python wheel (pip wheel), installed into a fresh venv: first run and Python tests there"
# Debian's interpreter (the one install_deps.sh gives numpy, pytest and dask), whatever python3
# comes first on PATH; --system-site-packages: numpy and the rest come from Debian, offline.
# The CMake build folder sits beside build/ci and has its flags (-DMAVMPC_WERROR=ON): ccache then
# serves every object of the ci build (the compiler sees the same relative paths).
wheel_root=build/wheel-ci
rm -rf "$wheel_root"
# --without-pip: Debian's pip (python3-pip, seen through --system-site-packages) installs into the
# venv all the same, and the venv is made in 0.3 s instead of 10.
/usr/bin/python3 -m venv --system-site-packages --without-pip "$wheel_root/venv"
"$wheel_root/venv/bin/python" -m pip wheel -q --no-build-isolation --no-deps --no-index \
  -w "$wheel_root/dist" --config-settings=cmake-args=-DMAVMPC_WERROR=ON \
  --config-settings=build-dir="$repo/$wheel_root" .
"$wheel_root/venv/bin/python" -m pip install -q --no-index "$wheel_root"/dist/mavmpc-*.whl
outside=$(mktemp -d)
(
  cd "$outside"
  # shellcheck disable=SC1091
  source "$repo/$wheel_root/venv/bin/activate"
  python -c "import mavmpc; print(mavmpc.run(mavmpc.data_path('scenarios/step_x.yaml'), 'nmpc'))" \
    > first_run.txt
  head -c 300 first_run.txt && echo " ..."
  # The ci suite's mypy cache: numpy's and the standard library's stubs are not read again.
  MAVMPC_SOURCE_DIR="$repo" MAVMPC_CLI="$repo/build/ci/bin/mavmpc" MAVMPC_EXPECT_INSTALLED=1 \
    MYPY_CACHE_DIR="$repo/build/ci/mypy_cache" PYTHONDONTWRITEBYTECODE=1 \
    python -m pytest -q -p no:cacheprovider "$repo/python/tests"
)
rm -rf "$outside"
stage_done "Python wheel"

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
