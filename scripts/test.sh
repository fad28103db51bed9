#!/usr/bin/env bash
# The README's second command: installs the dependencies, builds, and runs every test:
#   1. the Release build and its whole test suite (ctest),
#   2. a minute of fuzzing the server's request path (clang, libFuzzer, ASan + UBSan),
#   3. the test suite again, built with AddressSanitizer and UndefinedBehaviorSanitizer, all
#      but the learning tests (label `learning`: the agents' and the Python client's
#      Stable-Baselines3 and PyTorch training; sanitized, their training budgets take ten
#      times longer, and the same agent code runs sanitized in the agent tests, which train
#      and evaluate every agent against a real server), the emulated-CPU test (label `isa`:
#      qemu-user does not run ASan's shadow memory) and the comparison on a Dask cluster
#      (label `cluster`, which tests the script's orchestration, not the sanitized code).
# SVC_QUICK=1 runs only the first. Extra arguments go to the first build's cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
bash scripts/install-deps.sh
bash scripts/build.sh -DSVC_BUILD_TESTS=ON "$@"
(cd "${SVC_BUILD_DIR:-build}" && ctest --output-on-failure --timeout 900 -j "$jobs")
if [ "${SVC_QUICK:-0}" = 1 ]; then
  exit 0
fi

echo "== fuzzing the server's request path for 60 s"
bash scripts/fuzz.sh 60

echo "== the test suite under AddressSanitizer + UndefinedBehaviorSanitizer"
SVC_BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSVC_SANITIZE=ON -DSVC_BUILD_BENCH=OFF
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd build-asan && ctest --output-on-failure --timeout 1800 -j "$jobs" -LE "learning|isa|cluster")
