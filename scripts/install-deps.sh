#!/usr/bin/env bash
# Installs every Debian 12 package svc needs to build, test and run.
# One script for the README, .ci/run and docker/Dockerfile, so the three cannot drift.
# Safe to run twice: apt-get skips what is installed. Needs root (or sudo).
set -euo pipefail

BUILD_PACKAGES=(
  build-essential cmake pkg-config git
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler
  libeigen3-dev
  libopencv-dev
  libspdlog-dev libfmt-dev
  catch2 libcli11-dev
  clang clang-format libclang-rt-14-dev
)
# The shared libraries the built programs load: what a slim runtime image needs.
RUNTIME_LIBRARIES=(
  libzmq5 libprotobuf32 libspdlog1.10 libfmt9
  libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-videoio406
)
# The Python client, the comparison script and its plots.
PYTHON_PACKAGES=(
  python3 python3-zmq python3-protobuf python3-numpy python3-matplotlib python3-pil
)

case "${1:-all}" in
  build) PACKAGES=("${BUILD_PACKAGES[@]}") ;;
  runtime) PACKAGES=("${RUNTIME_LIBRARIES[@]}" "${PYTHON_PACKAGES[@]}") ;;
  all) PACKAGES=("${BUILD_PACKAGES[@]}" "${PYTHON_PACKAGES[@]}") ;;
  *) echo "usage: $0 [all|build|runtime]" >&2; exit 2 ;;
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
