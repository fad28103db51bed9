#!/usr/bin/env bash
# Instructions a batched step request costs svc-server and the C++ client, counted by
# callgrind (which the machine's load cannot change, unlike times). Two runs of STEPS and
# 6 x STEPS requests are differenced, so start-up, make and reset cancel out. The server
# runs with --threads 1 so that every instruction is on threads callgrind follows alike.
# A memcpy counts one instruction a byte here (rep movsb): a copy of the 256 copies'
# observations (124 KB) is ~124 k instructions.
#   scripts/wire_instructions.sh [SERVER [STEP_LOOP [COPIES [STEPS]]]]
# Defaults: build/server/daemon/svc-server, build/bench/wire/step_loop, 256 copies, 200.
# Needs valgrind (scripts/install-deps.sh profile).
set -euo pipefail
cd "$(dirname "$0")/.."
server="${1:-build/server/daemon/svc-server}"
loop="${2:-build/bench/wire/step_loop}"
copies="${3:-256}"
steps="${4:-200}"
command -v valgrind > /dev/null || { echo "needs valgrind: scripts/install-deps.sh profile" >&2; exit 2; }
dir="$(mktemp -d /tmp/svc-wire-instructions-XXXXXX)"
trap 'rm -rf "$dir"' EXIT

total() { grep -h '^summary' "$1" | awk '{print $2}'; }
for n in "$steps" "$((6 * steps))"; do
  valgrind --tool=callgrind --callgrind-out-file="$dir/server.$n" "$server" \
    --bind 'tcp://127.0.0.1:*' --endpoint-file "$dir/endpoint.$n" --log-level warn \
    --threads 1 > "$dir/server.$n.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do [ -s "$dir/endpoint.$n" ] && break; sleep 0.1; done
  valgrind --tool=callgrind --callgrind-out-file="$dir/client.$n" "$loop" \
    "$(cat "$dir/endpoint.$n")" "$copies" "$n" > "$dir/client.$n.log" 2>&1
  kill -INT "$pid"
  wait "$pid"
done
n1="$steps" n2="$((6 * steps))"
for side in server client; do
  a=$(total "$dir/$side.$n1") b=$(total "$dir/$side.$n2")
  echo "$side: $(((b - a) / (n2 - n1))) instructions a step request of $copies copies"
done
