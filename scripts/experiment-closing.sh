#!/usr/bin/env bash
# The closing numbers of the entrainment experiment for sand 200 um without cohesion:
# threshold (bracket, t_crit) and the rate at two u* on the seed's box (frozen deep grains,
# 3 d), then the same rate run at u* = 0.6 m/s without freezing, and the comparison of the two
# (rate, mean take-off speed and angles with their standard errors, cost).
#
#   scripts/experiment-closing.sh [BUILD_DIR]     (BUILD_DIR defaults to build-exp-w)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-exp-w}
exe=$build/dem/entrain-experiment
cd "$root"
/usr/bin/time -f "wall %e s" "$exe" run scenes/experiment/sand-200um.json
/usr/bin/time -f "wall %e s" "$exe" run scenes/experiment/sand-200um-unfrozen.json
python3 scripts/experiment-compare-frozen.py \
  out/experiment/sand-200um out/experiment/sand-200um-unfrozen 0.6000
