#!/usr/bin/env bash
# Builds the peer deposition scene (../shared/peers/liggghts/deposit.in: 8000 grains of 200 um,
# 40d x 20d x 60d, mu 0.3, Hooke with history, c = 0.2 sqrt(m k)) with LIGGGHTS and with
# entrain (scenes/experiment/liggghts-deposit.json, damping ratio 0.1414 so that entrain's
# c = 2 beta sqrt(m_eff k) equals LIGGGHTS's), and measures both beds with the same code
# (entrain-experiment metrics): porosity and coordination of the bulk slab [2 d, 5.6 d].
#
#   scripts/experiment-compare-liggghts.sh [BUILD_DIR] [NSETTLE]
# BUILD_DIR defaults to build-exp-w (holds dem/entrain-experiment); NSETTLE to 160000 steps.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-exp-w}
nsettle=${2:-160000}
exe=$build/dem/entrain-experiment
peer=$root/../shared/peers/liggghts/deposit.in
[ -x "$exe" ] || { echo "no $exe: build entrain-experiment first" >&2; exit 1; }
command -v liggghts >/dev/null || { echo "liggghts not found (apt-get install -y liggghts)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$peer" "$work/deposit.in"
# Full precision: the default %g keeps 6 digits (~1e-9 m here), coarser than the ~1e-5 d
# overlaps of a calm bed, which would turn most strict contacts into gaps.
printf 'dump dfinal all custom 1 bed.dump id type x y z radius vx vy vz\ndump_modify dfinal format "%%d %%d %%.15g %%.15g %%.15g %%.15g %%.15g %%.15g %%.15g"\nrun 0\n' >> "$work/deposit.in"
echo "LIGGGHTS: $nsettle settling steps (dt 1 us)..." >&2
t0=$(date +%s)
(cd "$work" && liggghts -var nsettle "$nsettle" -var nsteps 0 -in deposit.in -log none -echo none > liggghts.log)
t1=$(date +%s)
echo "entrain: bed of scenes/experiment/liggghts-deposit.json (cached after the first build)..." >&2
(cd "$root" && "$exe" bed scenes/experiment/liggghts-deposit.json --quiet --dump "$work/entrain.dump")
t2=$(date +%s)
echo "wall: liggghts $((t1 - t0)) s, entrain $((t2 - t1)) s (0 when cached)"
for gap in 0 0.001 0.01; do
  l=$("$exe" metrics "$work/bed.dump" --lx 0.008 --ly 0.004 --d 0.0002 --gap-d $gap --slab-top-d 5.6)
  e=$("$exe" metrics "$work/entrain.dump" --lx 0.008 --ly 0.004 --d 0.0002 --gap-d $gap --slab-top-d 5.6)
  echo "gap $gap d: liggghts $l"
  echo "gap $gap d: entrain  $e"
  python3 - "$l" "$e" <<'PY'
import json, sys
l, e = json.loads(sys.argv[1]), json.loads(sys.argv[2])
for k in ("porosity", "coordination"):
    print(f"  {k}: entrain/liggghts - 1 = {e[k] / l[k] - 1:+.4f}")
PY
done
