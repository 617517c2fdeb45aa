#!/usr/bin/env bash
# Builds the scheme-loader fuzzer with clang (libFuzzer + ASan + UBSan) and runs it for a
# bounded time, seeded with the bad-file corpus and the shipped schemes.
#   scripts/run-fuzz.sh [SECONDS]   (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
case "$seconds" in
  ''|*[!0-9]*) echo "run-fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2 ;;
esac
[ "$seconds" -ge 1 ] || { echo "run-fuzz.sh: SECONDS must be >= 1" >&2; exit 2; }
command -v clang++ >/dev/null || { echo "run-fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
build=build/fuzz
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DENTRAIN_FUZZ=ON -DENTRAIN_BUILD_TOOLS=OFF \
      -DENTRAIN_BUILD_TESTS=OFF -DENTRAIN_BUILD_BENCH=OFF -DENTRAIN_BUILD_FORTRAN=OFF -DENTRAIN_INSTALL=OFF >"$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target entrain_fuzz_loader -j"$(nproc)"
work="$build/corpus"
rm -rf "$work" && mkdir -p "$work"
cp tests/runtime/corpus/*.json schemes/*.json tests/runtime/data/*.json "$work"/
echo "run-fuzz.sh: fuzzing the scheme loader for ${seconds}s" >&2
"$build/src/entrain_fuzz_loader" -max_total_time="$seconds" -max_len=16384 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$work"
