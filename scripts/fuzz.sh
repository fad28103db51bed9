#!/usr/bin/env bash
# Builds the server's libFuzzer harness with clang, ASan and UBSan, seeds a corpus of valid
# requests, and fuzzes for ${1:-60} seconds (CI runs a minute; a long run: fuzz.sh 3600).
# Fails on any crash, sanitizer report or unanswered input.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build_dir="${SVC_FUZZ_BUILD_DIR:-build-fuzz}"
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSVC_FUZZ=ON -DSVC_SANITIZE=ON -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" \
  -DSVC_BUILD_AGENT=OFF -DSVC_BUILD_CLIENT=OFF -DSVC_BUILD_TESTS=OFF -DSVC_BUILD_BENCH=OFF >/dev/null
cmake --build "$build_dir" -j "$(nproc)" --target server_fuzzer make_corpus
corpus="$build_dir/fuzz-corpus"
mkdir -p "$corpus"
"$build_dir/fuzz/make_corpus" "$corpus"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
"$build_dir/fuzz/server_fuzzer" "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build_dir/" 2>&1 | tail -n 25
echo "fuzz: ${seconds} s without a crash, a sanitizer report or an unanswered input"
