#!/usr/bin/env bash
# Side-by-side throughput of the dense-bed phase of the peer deposition scene
# (../shared/peers/README.md) for LIGGGHTS, LAMMPS and entrain-dem, on this machine, in one run.
#
#   scripts/bench-peers.sh [BUILD_DIR]
#   env: NSETTLE (80000) NSTEPS (20000) REPEATS (3) THREADS ("1 2": entrain thread counts)
#        PEERS (/work/shared/peers) OUT (bench-peers-out)
#
# Each code runs NSETTLE deposition steps, then NSTEPS timed steps; throughput = N * S / T
# particle-steps/s of the timed phase ("Loop time of T ... for S steps with N atoms" for the
# peers, "timed phase:" for entrain-dem). Runs are interleaved (code A, B, C, A, B, C, ...) so
# that load from other users of the machine hits all codes alike; medians of REPEATS are
# reported with the ratios entrain / faster peer and entrain 2 threads / 1 thread.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$ROOT/build-dem}"
NSETTLE="${NSETTLE:-80000}"
NSTEPS="${NSTEPS:-20000}"
REPEATS="${REPEATS:-3}"
THREADS="${THREADS:-1 2}"
PEERS="${PEERS:-$ROOT/../shared/peers}"
OUT="${OUT:-$ROOT/bench-peers-out}"
DEM="$BUILD/dem/entrain-dem"
SCENE="$ROOT/scenes/dem/deposit.json"

for tool in liggghts lmp; do
  if ! command -v "$tool" > /dev/null; then
    echo "installing $tool (apt-get install -y liggghts lammps)" >&2
    apt-get install -y liggghts lammps > /dev/null
  fi
done
[ -x "$DEM" ] || { echo "no $DEM: build first (cmake --build $BUILD --target entrain-dem)" >&2; exit 2; }
[ -f "$PEERS/liggghts/deposit.in" ] || { echo "no peer inputs in $PEERS" >&2; exit 2; }
mkdir -p "$OUT"

# "Loop time of T on P procs for S steps with N atoms": the last such line is the timed phase.
peer_rate() { grep "Loop time of" "$1" | tail -1 | awk '{print $9 * $12 / $4}'; }

declare -A RATES
run_one() {  # name, repeat
  local name="$1" k="$2" log="$OUT/$1.$2.log"
  case "$name" in
    liggghts) (cd "$PEERS/liggghts" && liggghts -var nsettle "$NSETTLE" -var nsteps "$NSTEPS" \
                 -in deposit.in -log none -echo none) > "$log" 2>&1
              RATES[$name]+="$(peer_rate "$log") " ;;
    lammps)   (cd "$PEERS/lammps" && lmp -var nsettle "$NSETTLE" -var nsteps "$NSTEPS" \
                 -in deposit.in -log none -echo none) > "$log" 2>&1
              RATES[$name]+="$(peer_rate "$log") " ;;
    entrain-*) local t="${name#entrain-}"; t="${t%t}"
              OMP_WAIT_POLICY=passive "$DEM" "$SCENE" --threads "$t" --steps $((NSETTLE + NSTEPS)) \
                 --timed-steps "$NSTEPS" --out "$OUT/entrain-$t" --quiet > "$log" 2>&1
              RATES[$name]+="$(grep '^timed phase' "$log" | awk '{print $(NF-1)}') " ;;
  esac
  echo "  $name repeat $k: $(echo ${RATES[$name]} | awk '{print $NF}') particle-steps/s" >&2
}

CODES="liggghts lammps"
for t in $THREADS; do CODES="$CODES entrain-${t}t"; done
echo "bench-peers: NSETTLE=$NSETTLE NSTEPS=$NSTEPS REPEATS=$REPEATS on $(nproc) cores, $(date -u +%FT%TZ)" >&2
for k in $(seq 1 "$REPEATS"); do
  for c in $CODES; do run_one "$c" "$k"; done
done

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {if (NR % 2) print a[(NR+1)/2]; else print (a[NR/2] + a[NR/2+1]) / 2}'; }
echo "code median_particle_steps_per_s all_repeats"
declare -A MED
for c in $CODES; do
  MED[$c]="$(echo "${RATES[$c]}" | median)"
  printf "%-12s %.4g   %s\n" "$c" "${MED[$c]}" "${RATES[$c]}"
done
best_peer=$(awk -v a="${MED[liggghts]}" -v b="${MED[lammps]}" 'BEGIN {print (a > b) ? a : b}')
for t in $THREADS; do
  awk -v e="${MED[entrain-${t}t]}" -v p="$best_peer" -v t="$t" \
    'BEGIN {printf "ratio entrain(%d thread(s)) / faster peer = %.3f\n", t, e / p}'
done
first=$(echo $THREADS | awk '{print $1}')
for t in $THREADS; do
  [ "$t" = "$first" ] && continue
  awk -v a="${MED[entrain-${t}t]}" -v b="${MED[entrain-${first}t]}" -v t="$t" -v f="$first" \
    'BEGIN {printf "speed-up %d threads / %d thread = %.3f\n", t, f, a / b}'
done
