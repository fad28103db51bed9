#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds, and runs the main job: a
# server, the agents trained and evaluated on the same held-out maps, and the comparison
# (results/compare.md, compare.png, compare.csv, episode_<agent>.gif). Extra arguments go
# to scripts/compare_agents (e.g. --train-steps 20000 --episodes 10 for a quick look).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
exec /usr/bin/python3 scripts/compare_agents --build "${SVC_BUILD_DIR:-build}" "$@"
