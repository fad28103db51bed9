#!/usr/bin/env bash
# Builds docker/Dockerfile's images and runs them, on a machine without a Docker engine:
#   1. builds `svc-server:check` (stage `server`) and `svc:check` (stage `runtime`) with
#      ../shared/tools/oci-image.sh's buildah (chroot isolation, local debian:12 bases);
#   2. prints each image's size and what it adds to debian:12-slim, and fails when the
#      server image adds more than 100 MB;
#   3. starts the server image's svc-server bound to loopback, and checks that the host's
#      Python client (client/python, pip-installed into a throwaway venv) makes, steps and
#      renders against it, and that the runtime image's svc-agent trains and evaluates on it;
#   4. runs the image's own svc-server and svc-agent (a short train, then eval) under
#      `qemu-x86_64 -cpu Haswell`, the oldest CPU x86-64-v3 promises, and checks that the
#      same svc-agent dies of an illegal instruction under `-cpu Nehalem` (no AVX): the
#      build really targets AVX2, by decision, and the check can fail.
# Not part of .ci/run: the first build makes the base images with debootstrap and compiles
# everything inside the image (about 40 minutes on 2 cores: docs/operations.md, Docker); later builds reuse the layers.
# Usage: bash scripts/container-check.sh [--no-build]   (--no-build: check the images built last)
set -euo pipefail
cd "$(dirname "$0")/.."
TOOL=${SVC_OCI_TOOL:-../shared/tools/oci-image.sh}
STORE=(--storage-driver vfs)
SERVER_IMAGE=svc-server:check
RUNTIME_IMAGE=svc:check
BASE_IMAGE=docker.io/library/debian:12-slim
MAX_SERVER_ADDED_MB=100
PYTHON=/usr/bin/python3
work=$(mktemp -d /tmp/svc-container-check.XXXXXX)
pids=()
containers=()
cleanup() {
  # Each background program leads its own process group (setsid): the group holds buildah,
  # the chroot's svc-server or qemu.
  for pid in "${pids[@]}"; do kill -- "-$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  for ctr in "${containers[@]}"; do
    buildah "${STORE[@]}" umount "$ctr" >/dev/null 2>&1 || true
    buildah "${STORE[@]}" rm "$ctr" >/dev/null 2>&1 || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
step=0
stage() { step=$((step + 1)); echo "== [$step] $*"; }
fail() { echo "container-check: FAILED: $*" >&2; exit 1; }
free_port() { "$PYTHON" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
# Waits until a svc-server answers on loopback port $1 (a bare TCP connect is enough); making
# the container copies the image first (buildah's vfs storage), which takes a while.
wait_port() {
  # (On failure the server's log is printed: the work folder goes with the exit.)
  for _ in $(seq 1 1800); do
    "$PYTHON" -c "import socket,sys; s=socket.socket(); sys.exit(s.connect_ex(('127.0.0.1',$1)))" && return 0
    sleep 0.1
  done
  tail -20 "$work"/*server.log >&2 || true
  fail "no svc-server on port $1 after 180 s"
}
# Runs CMD in a fresh container of IMAGE, as the image's user, with the host's network (what
# oci-image.sh run does). The base images here are made by debootstrap in a mktemp folder, so
# their / is 0700 (a layer does not carry the root folder's mode) and the image's user could
# reach no program: the container's root is opened to 0755, as Docker Hub's bases have it.
new_container() {
  ctr=$(buildah "${STORE[@]}" from --pull-never "$1")
  containers+=("$ctr")
  chmod 755 "$(buildah "${STORE[@]}" mount "$ctr")"
}
run_in() { buildah "${STORE[@]}" run --isolation chroot --network host "$@"; }
mb() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1e6 }'; }
image_bytes() { podman "${STORE[@]}" image inspect --format '{{.Size}}' "$1"; }

bash scripts/install-deps.sh container-check >/dev/null

if [ "${1:-}" != "--no-build" ]; then
  stage "building $RUNTIME_IMAGE (docker/Dockerfile, all stages) with $TOOL"
  nice -n 10 bash "$TOOL" build docker/Dockerfile "$RUNTIME_IMAGE" > "$work/build.log" 2>&1 ||
    { tail -40 "$work/build.log"; fail "the image build"; }
  stage "building $SERVER_IMAGE (stage server; the layers are the build's above)"
  # The tool builds a Dockerfile's last stage; the server stage is selected with --target,
  # with the tool's own storage and isolation.
  nice -n 10 buildah "${STORE[@]}" bud --isolation chroot --pull=never --layers --target server \
    -f docker/Dockerfile -t "$SERVER_IMAGE" . > "$work/build-server.log" 2>&1 ||
    { tail -40 "$work/build-server.log"; fail "the server image build"; }
fi

stage "image sizes"
base=$(image_bytes "$BASE_IMAGE")
server=$(image_bytes "$SERVER_IMAGE")
runtime=$(image_bytes "$RUNTIME_IMAGE")
server_added=$((server - base))
echo "   $BASE_IMAGE (base): $(mb "$base") MB"
echo "   $SERVER_IMAGE: $(mb "$server") MB, $(mb "$server_added") MB over the base"
echo "   $RUNTIME_IMAGE: $(mb "$runtime") MB, $(mb $((runtime - base))) MB over the base"
[ "$server_added" -le $((MAX_SERVER_ADDED_MB * 1000000)) ] ||
  fail "the server image adds $(mb "$server_added") MB to its base, more than $MAX_SERVER_ADDED_MB MB"

stage "the server image's svc-server on loopback"
port=$(free_port)
new_container "$SERVER_IMAGE"
setsid buildah "${STORE[@]}" run --isolation chroot --network host "$ctr" -- \
  svc-server --bind "tcp://127.0.0.1:$port" > "$work/server.log" 2>&1 &
pids+=($!)
wait_port "$port"
endpoint="tcp://127.0.0.1:$port"
echo "   serving on $endpoint"

stage "the host's Python client (pip install --no-build-isolation ./client/python) against it"
"$PYTHON" -m venv --system-site-packages "$work/venv" >/dev/null
"$work/venv/bin/pip" install -q --no-build-isolation --no-index ./client/python > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; fail "pip install ./client/python"; }
(cd "$work" && "$work/venv/bin/python" - "$endpoint" "$work/render.png" <<'EOF')
import sys
import numpy as np
from svc_client import SvcEnv, SvcVectorEnv
address, png = sys.argv[1], sys.argv[2]
with SvcEnv(address, seed=7, render_mode="rgb_array", height=16, width=16, max_steps=50,
            collision="bump") as env:
    obs, info = env.reset()
    steps, total = 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(steps % 4)
        steps, total = steps + 1, total + reward
        if terminated or truncated:
            break
    frame = env.render()
assert obs.shape == (4, 11, 11) and steps == 50 and info["steps"] == 50, (obs.shape, steps, info)
assert frame.ndim == 3 and frame.shape[2] == 3 and (frame == [255, 0, 0]).all(axis=2).any()
with SvcVectorEnv(address, num_envs=8, seed=1, height=16, width=16) as envs:
    envs.reset()
    _, rewards, _, _, infos = envs.step(np.zeros(8, dtype=np.int64))
    assert rewards.shape == (8,) and (infos["steps"] == 1).all()
print(f"   SvcEnv: 50 steps, return {total:.2f}, cleaned {info['cleaned']}, render "
      f"{frame.shape[0]}x{frame.shape[1]}; SvcVectorEnv: 8 copies stepped")
EOF

stage "the runtime image's svc-agent trains and evaluates against it"
agent_flags=(--connect "$endpoint" --height 12 --width 12 --max-steps 60 --collision bump)
new_container "$RUNTIME_IMAGE"
run_in "$ctr" -- sh -c "svc-agent train --algo a2c ${agent_flags[*]} --envs 8 \
    --steps 4000 --seed 1 --save /tmp/a2c.ckpt --progress-every 60 && svc-agent eval --algo a2c \
    --load /tmp/a2c.ckpt ${agent_flags[*]} --envs 4 --episodes 8 --seed 900000" \
  > "$work/agent.log" 2>&1 || { tail -30 "$work/agent.log"; fail "svc-agent in $RUNTIME_IMAGE"; }
grep -E "^(dirt_cleaned|efficiency) " "$work/agent.log" | sed 's/^/   eval (mean, sd, min, max): /'

stage "the image's svc-server and svc-agent under qemu-x86_64 -cpu Haswell (x86-64-v3)"
ctr=$(buildah "${STORE[@]}" from --pull-never "$RUNTIME_IMAGE")
containers+=("$ctr")
root=$(buildah "${STORE[@]}" mount "$ctr")
# -L: the image's own loader and libraries; qemu finds every file under the image root first.
emulate() {
  local cpu=$1 program=$2
  shift 2
  qemu-x86_64 -cpu "$cpu" -L "$root" "$root/opt/svc/bin/$program" "$@"
}
qport=$(free_port)
setsid qemu-x86_64 -cpu Haswell -L "$root" "$root/opt/svc/bin/svc-server" \
  --bind "tcp://127.0.0.1:$qport" > "$work/qemu-server.log" 2>&1 &
pids+=($!)
wait_port "$qport"
qflags=(--connect "tcp://127.0.0.1:$qport" --height 12 --width 12 --max-steps 60 --collision bump)
start=$(date +%s)
emulate Haswell svc-agent train --algo a2c "${qflags[@]}" --envs 4 --steps 2000 --seed 1 \
  --save "$work/qemu-a2c.ckpt" --progress-every 60 > "$work/qemu-train.log" 2>&1 ||
  { tail -20 "$work/qemu-train.log"; fail "svc-agent train under -cpu Haswell"; }
emulate Haswell svc-agent eval --algo a2c --load "$work/qemu-a2c.ckpt" "${qflags[@]}" --envs 4 \
  --episodes 4 --seed 900000 > "$work/qemu-eval.log" 2>&1 ||
  { tail -20 "$work/qemu-eval.log"; fail "svc-agent eval under -cpu Haswell"; }
echo "   train (2,000 steps) + eval (4 episodes) under Haswell: $(( $(date +%s) - start )) s"
grep -E "^dirt_cleaned " "$work/qemu-eval.log" | sed 's/^/   eval (mean, sd, min, max): /'

stage "the same svc-agent under qemu-x86_64 -cpu Nehalem (no AVX) must die of SIGILL"
set +e
emulate Nehalem svc-agent train --algo a2c "${qflags[@]}" --envs 4 --steps 200 --seed 1 \
  > "$work/qemu-nehalem.log" 2>&1
status=$?
set -e
[ "$status" -eq 132 ] || { tail -5 "$work/qemu-nehalem.log"; fail "under Nehalem svc-agent exited $status, not 132 (SIGILL)"; }
echo "   exit 132: $(grep -m1 -o 'Illegal instruction' "$work/qemu-nehalem.log" || echo SIGILL)"

echo "container-check: passed (server image $(mb "$server_added") MB over $BASE_IMAGE," \
  "runtime image $(mb "$runtime") MB)"
