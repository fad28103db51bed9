#!/usr/bin/env bash
# Installs every Debian 12 package svc needs to build, test and run.
# One script for the README, .ci/run and docker/Dockerfile, so the three cannot drift.
# Safe to run twice: apt-get skips what is installed. Needs root (or sudo).
set -euo pipefail

BUILD_PACKAGES=(
  build-essential cmake pkg-config git
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler zlib1g-dev
  libeigen3-dev
  libpng-dev libgif-dev libopencv-dev
  libspdlog-dev libfmt-dev
  catch2 libcli11-dev
  clang clang-format libclang-rt-14-dev
)
# The shared libraries svc-server loads: all a server image needs (docker/Dockerfile's
# `server` stage). PNG through libpng, so no OpenCV here.
SERVER_LIBRARIES=(
  libzmq5 libprotobuf32 libspdlog1.10 libfmt9 libpng16-16
)
# What svc-agent loads besides: GIF films through giflib, videos through OpenCV's videoio,
# checkpoints' CRC-32 through zlib.
AGENT_LIBRARIES=(
  zlib1g libgif7 libopencv-core406 libopencv-imgproc406 libopencv-videoio406
)
# The Python client, the comparison script and its plots.
PYTHON_PACKAGES=(
  python3 python3-zmq python3-protobuf python3-numpy python3-matplotlib python3-pil
)
# pip install --no-build-isolation ./client/python into a venv (tests/client/python/test_install.py);
# Gymnasium's check_env (test_gymnasium.py, vendored Gymnasium) imports cloudpickle; the
# compose check (tests/docker/test_compose.py) parses YAML; compare_agents --cluster runs on
# Dask distributed (its scheduler and workers), and its test (tests/scripts/
# test_compare_cluster.py) watches the workers' processes with psutil; the vendored
# Stable-Baselines3 (svc_client.sb3's tests) and the PyTorch example
# (client_examples/python/ppo_torch.py) need PyTorch and pandas.
PYTHON_DEV_PACKAGES=(
  python3-venv python3-pip python3-setuptools python3-cloudpickle python3-typing-extensions
  python3-yaml python3-distributed python3-psutil python3-torch python3-pandas
)
# scripts/container-check.sh runs the image's programs under an emulated Haswell and Nehalem,
# and tests/agent/cli/isa_test.cc trains under an emulated Haswell.
CONTAINER_CHECK_PACKAGES=(
  qemu-user
)

# scripts/wire_instructions.sh counts instructions under callgrind.
PROFILE_PACKAGES=(
  valgrind
)
# The metrics tests (tests/server/daemon/metrics_test.cc) check svc-server's /metrics page and
# docs/operations.md's scrape config with promtool, from Debian's Prometheus (nothing is started).
METRICS_TEST_PACKAGES=(
  prometheus
)

case "${1:-all}" in
  build) PACKAGES=("${BUILD_PACKAGES[@]}") ;;
  server) PACKAGES=("${SERVER_LIBRARIES[@]}") ;;
  runtime) PACKAGES=("${SERVER_LIBRARIES[@]}" "${AGENT_LIBRARIES[@]}" "${PYTHON_PACKAGES[@]}") ;;
  all) PACKAGES=("${BUILD_PACKAGES[@]}" "${PYTHON_PACKAGES[@]}" "${PYTHON_DEV_PACKAGES[@]}"
    "${CONTAINER_CHECK_PACKAGES[@]}" "${METRICS_TEST_PACKAGES[@]}") ;;
  container-check) PACKAGES=("${CONTAINER_CHECK_PACKAGES[@]}") ;;
  profile) PACKAGES=("${PROFILE_PACKAGES[@]}") ;;
  *) echo "usage: $0 [all|build|server|runtime|container-check|profile]" >&2; exit 2 ;;
esac

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
