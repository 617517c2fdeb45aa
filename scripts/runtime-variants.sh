#!/usr/bin/env bash
# Distribution error against time per launch vector for the exact and fast transforms:
# writes docs/perf/runtime-variants.csv and the log-log plot docs/perf/runtime-variants.png.
#   scripts/runtime-variants.sh [BUILD_DIR] [MAX_N]   (MAX_N default 10000000, about a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
max_n="${2:-10000000}"
bin="$build/bench/runtime/entrain_runtime_variants"
[ -x "$bin" ] || { echo "runtime-variants.sh: $bin not built (configure with -DENTRAIN_BUILD_BENCH=ON)" >&2; exit 2; }
mkdir -p docs/perf
csv=docs/perf/runtime-variants.csv
taskset -c 0 "$bin" "$max_n" > "$csv"
command -v gnuplot >/dev/null || { echo "runtime-variants.sh: gnuplot not found; wrote $csv only" >&2; exit 0; }
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output 'docs/perf/runtime-variants.png'
set datafile separator ','
set logscale xy
set xlabel 'CPU time per launch vector (ns, median of 5, one core)'
set ylabel 'largest KS distance of speed, alpha, beta from the analytic CDF'
set title 'entrain runtime: distribution error against cost (labels: sample size)'
set key top right
max3(a,b,c) = (a > b ? (a > c ? a : c) : (b > c ? b : c))
plot '$csv' using (stringcolumn(1) eq 'exact' ? \$7 : NaN):(max3(\$3,\$4,\$5)) with linespoints pt 7 title 'exact (53-bit uniforms, libm)', \
     '$csv' using (stringcolumn(1) eq 'fast' ? \$7 : NaN):(max3(\$3,\$4,\$5)) with linespoints pt 5 title 'fast (32-bit uniforms, own polynomials)', \
     '$csv' using (stringcolumn(1) eq 'fast' ? \$7 : NaN):6:(sprintf('%d', \$2)) with labels offset 1,0.5 notitle, \
     '$csv' using (stringcolumn(1) eq 'exact' ? \$7 : NaN):6 with points pt 1 lc rgb 'gray' title 'statistical noise floor 0.87/sqrt(n)'
GP
echo "runtime-variants.sh: wrote $csv and docs/perf/runtime-variants.png" >&2
