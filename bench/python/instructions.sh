#!/usr/bin/env bash
# Instructions a batched step request of COPIES copies costs the Python client (SvcVectorEnv:
# svc_client.compiled_reader's reply reader; the reply walked in Python by reply_decoder, its
# metrics read by the compiled Infos reader or by numpy as where no _reply_reader.so is built;
# protobuf's parser as before svc_client read replies itself), and the C++ client beside it, counted by callgrind (which the machine's load cannot change, unlike times). Each
# client runs STEPS and 6 x STEPS requests, differenced, so start-up, imports, make and reset
# cancel out; the server (not counted) is the same build for all three.
# A memcpy counts one instruction a byte (rep movsb): the C++ client's copy of 256 copies'
# observations (124 KB) is ~124 k of its count; the Python client copies none.
#   bench/python/instructions.sh [BUILD [COPIES [STEPS]]]      (defaults: build 256 100)
# Needs valgrind (scripts/install-deps.sh profile).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
copies="${2:-256}"
steps="${3:-100}"
command -v valgrind > /dev/null || { echo "needs valgrind: scripts/install-deps.sh profile" >&2; exit 2; }
dir="$(mktemp -d /tmp/svc-python-instructions-XXXXXX)"
"$build/server/daemon/svc-server" --bind 'tcp://127.0.0.1:*' --endpoint-file "$dir/endpoint" \
  --log-level warn > "$dir/server.log" 2>&1 &
server=$!
trap 'kill "$server" 2> /dev/null; wait "$server" 2> /dev/null; rm -rf "$dir"' EXIT
for _ in $(seq 600); do [ -s "$dir/endpoint" ] && break; sleep 0.1; done
endpoint="$(cat "$dir/endpoint")"

total() { grep -h '^summary' "$1" | awk '{print $2}'; }
count() {  # NAME COMMAND...: instructions per request of COMMAND ENDPOINT COPIES N
  local name="$1" n
  shift
  for n in "$steps" "$((6 * steps))"; do
    PYTHONPATH="$build/python" valgrind --tool=callgrind --callgrind-out-file="$dir/$name.$n" \
      "$@" "$endpoint" "$copies" "$n" > "$dir/$name.$n.log" 2>&1
  done
  local a b
  a=$(total "$dir/$name.$steps") b=$(total "$dir/$name.$((6 * steps))")
  echo "$(((b - a) / (5 * steps)))"
}
py=$(count python /usr/bin/python3 bench/python/step_loop.py)
walk=$(count walk /usr/bin/python3 bench/python/step_loop.py --python-walk)
np_metrics=$(count numpy /usr/bin/python3 bench/python/step_loop.py --numpy-metrics)
pb=$(count protobuf /usr/bin/python3 bench/python/step_loop.py --protobuf)
cpp=$(count cpp "$build/bench/wire/step_loop")
echo "Python client, compiled reply reader: $py instructions a step request of $copies copies"
echo "Python client, reply_decoder walking the reply in Python: $walk instructions a step request of $copies copies"
echo "Python client, reply_decoder, numpy's metrics decode: $np_metrics instructions a step request of $copies copies"
echo "Python client, protobuf's parser: $pb instructions a step request of $copies copies"
echo "C++ client (Client::step into a reused Batch): $cpp instructions a step request of $copies copies"
echo "{\"copies\": $copies, \"python_wire\": $py, \"python_walk\": $walk, \"python_numpy_metrics\": $np_metrics, \"python_protobuf\": $pb, \"cpp\": $cpp}"
