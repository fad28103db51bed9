#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds, and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir="${SVC_BUILD_DIR:-build}"
mkdir -p results
"$build_dir"/server/sim/svc-sim-demo --generator rooms --seed 1 --steps 300 --out results/episode.png
echo "main: wrote results/episode.png"
