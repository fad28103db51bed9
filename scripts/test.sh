#!/usr/bin/env bash
# The README's second command: installs the dependencies, builds, and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh "$@"
cd "${SVC_BUILD_DIR:-build}"
ctest --output-on-failure --timeout 600 -j "$(nproc)"
