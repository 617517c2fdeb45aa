#!/usr/bin/env bash
# Launch-vector throughput of libentrain against the GSL baseline, in one binary and one run
# (docs/perf/runtime.md). Median of repeats; CPU time per item, because CI and shared machines
# run other jobs beside it.
#   scripts/runtime-bench.sh [BUILD_DIR] [REPETITIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
reps="${2:-5}"
bin="$build/bench/runtime/entrain_bench_runtime"
[ -x "$bin" ] || { echo "runtime-bench.sh: $bin not built (configure with -DENTRAIN_BUILD_BENCH=ON)" >&2; exit 2; }
taskset -c 0 "$bin" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 --benchmark_format=console 2>&1 | grep -E "median|^Run|^CPU|^Load"
