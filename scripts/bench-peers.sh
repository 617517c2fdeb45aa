#!/usr/bin/env bash
# Side-by-side throughput of the dense-bed phase of the peer deposition scene
# (../shared/peers/README.md) for LIGGGHTS, LAMMPS and entrain-dem, on this machine, in one run.
#
#   scripts/bench-peers.sh [BUILD_DIR]
#   env: NSETTLE (80000) NSTEPS (20000) REPEATS (3) THREADS ("1 2": entrain thread counts)
#        PEERS (/work/shared/peers) OUT (bench-peers-out)
#        BASELINE (unset: a second entrain build, e.g. today's main, run interleaved with BUILD at
#        every thread count; the table then adds the ratio BUILD / BASELINE per repeat)
#        SKIP_PEERS (unset: 1 runs the entrain builds only, for an old-vs-new comparison)
#        WAIT_POLICY (unset: libgomp's default, spin briefly then sleep; "passive" sleeps at once,
#        which costs a futex wake-up per parallel region: 2 threads ran at 1.2x instead of 1.5x)
#
# Each code runs NSETTLE deposition steps, then NSTEPS timed steps; throughput = N * S / T
# particle-steps/s of the timed phase ("Loop time of T ... for S steps with N atoms" for the
# peers, "timed phase:" for entrain-dem). Runs are interleaved (code A, B, C, A, B, C, ...) so
# that load from other users of the machine hits all codes alike; medians of REPEATS are
# reported with the ratios entrain / faster peer and entrain 2 threads / 1 thread.
# On a machine shared with other work the wall-clock rates measure the share each code got; a
# second table divides by the CPU time of the timed phase instead (LAMMPS: loop time x its "CPU
# use"; LIGGGHTS: process CPU time x the phase's share of the loop time; entrain-dem: the CPU
# time it prints, all threads summed, so it is a per-core figure, not a thread speed-up).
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

SKIP_PEERS="${SKIP_PEERS:-0}"
BASE_DEM="${BASELINE:+$BASELINE/dem/entrain-dem}"
for tool in liggghts lmp; do
  [ "$SKIP_PEERS" = 1 ] && break
  if ! command -v "$tool" > /dev/null; then
    echo "installing $tool (apt-get install -y liggghts lammps)" >&2
    apt-get install -y liggghts lammps > /dev/null
  fi
done
[ -x "$DEM" ] || { echo "no $DEM: build first (cmake --build $BUILD --target entrain-dem)" >&2; exit 2; }
[ -z "$BASE_DEM" ] || [ -x "$BASE_DEM" ] || { echo "no $BASE_DEM (BASELINE)" >&2; exit 2; }
[ -f "$PEERS/liggghts/deposit.in" ] || { echo "no peer inputs in $PEERS" >&2; exit 2; }
mkdir -p "$OUT"

# "Loop time of T on P procs for S steps with N atoms": the last such line is the timed phase.
peer_rate() { grep "Loop time of" "$1" | tail -1 | awk '{print $9 * $12 / $4}'; }
lammps_cpu_rate() {
  local loop pct
  loop=$(grep "Loop time of" "$1" | tail -1)
  pct=$(grep "% CPU use" "$1" | tail -1 | awk '{print $1}' | tr -d '%')
  echo "$loop" | awk -v p="$pct" '{print $9 * $12 / ($4 * p / 100)}'
}
liggghts_cpu_rate() {  # log, file with "user sys" CPU seconds of the whole process
  local cpu
  cpu=$(awk '{print $1 + $2}' "$2")
  grep "Loop time of" "$1" | awk -v c="$cpu" '{t[NR] = $4; s[NR] = $9; n[NR] = $12; tot += $4}
    END {share = t[NR] / tot; print s[NR] * n[NR] / (c * share)}'
}

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {if (NR % 2) print a[(NR+1)/2]; else print (a[NR/2] + a[NR/2+1]) / 2}'; }
declare -A RATES CPURATES
run_one() {  # name, repeat
  local name="$1" k="$2" log="$OUT/$1.$2.log"
  case "$name" in
    liggghts) (cd "$PEERS/liggghts" && /usr/bin/time -f "%U %S" -o "$OUT/liggghts.$k.cpu" \
                 liggghts -var nsettle "$NSETTLE" -var nsteps "$NSTEPS" \
                 -in deposit.in -log none -echo none) > "$log" 2>&1
              RATES[$name]+="$(peer_rate "$log") "
              CPURATES[$name]+="$(liggghts_cpu_rate "$log" "$OUT/liggghts.$k.cpu") " ;;
    lammps)   (cd "$PEERS/lammps" && lmp -var nsettle "$NSETTLE" -var nsteps "$NSTEPS" \
                 -in deposit.in -log none -echo none) > "$log" 2>&1
              RATES[$name]+="$(peer_rate "$log") "
              CPURATES[$name]+="$(lammps_cpu_rate "$log") " ;;
    entrain-*|base-*) local t="${name#*-}" bin="$DEM"; t="${t%t}"
              [ "${name%%-*}" = base ] && bin="$BASE_DEM"
              env ${WAIT_POLICY:+OMP_WAIT_POLICY=$WAIT_POLICY} "$bin" "$SCENE" --threads "$t" --steps $((NSETTLE + NSTEPS)) \
                 --timed-steps "$NSTEPS" --out "$OUT/$name" --quiet > "$log" 2>&1
              RATES[$name]+="$(grep '^timed phase:' "$log" | awk '{print $(NF-1)}') "
              CPURATES[$name]+="$(grep -h '^timed phase' "$log" | awk '/^timed phase:/ {ps = $3 * $6} /^timed phase cpu:/ {c = $4} END {print ps / c}') " ;;
  esac
  echo "  $name repeat $k: $(echo ${RATES[$name]} | awk '{print $NF}') particle-steps/s (wall)," \
       "$(echo ${CPURATES[$name]} | awk '{print $NF}') per CPU-second" >&2
}

CODES="liggghts lammps"
[ "$SKIP_PEERS" = 1 ] && CODES=""
for t in $THREADS; do
  CODES="$CODES entrain-${t}t"
  [ -n "$BASE_DEM" ] && CODES="$CODES base-${t}t"
done
echo "bench-peers: NSETTLE=$NSETTLE NSTEPS=$NSTEPS REPEATS=$REPEATS on $(nproc) cores, $(date -u +%FT%TZ)" >&2
for k in $(seq 1 "$REPEATS"); do
  for c in $CODES; do run_one "$c" "$k"; done
done

echo "code median_particle_steps_per_s all_repeats"
declare -A MED
for c in $CODES; do
  MED[$c]="$(echo "${RATES[$c]}" | median)"
  printf "%-12s %.4g   %s\n" "$c" "${MED[$c]}" "${RATES[$c]}"
done
for t in $THREADS; do
  [ -n "$BASE_DEM" ] || break
  ratios=$(paste <(echo "${RATES[entrain-${t}t]}" | tr ' ' '\n' | grep -v '^$') \
                 <(echo "${RATES[base-${t}t]}" | tr ' ' '\n' | grep -v '^$') |
           awk '{printf "%.3f ", $1 / $2}')
  printf "ratio BUILD / BASELINE (%d thread(s)): median %.3f, per repeat %s\n" "$t" \
    "$(echo "$ratios" | median)" "$ratios"
done
[ "$SKIP_PEERS" = 1 ] && exit 0
best_peer=$(awk -v a="${MED[liggghts]}" -v b="${MED[lammps]}" 'BEGIN {print (a > b) ? a : b}')
for t in $THREADS; do
  awk -v e="${MED[entrain-${t}t]}" -v p="$best_peer" -v t="$t" \
    'BEGIN {printf "ratio entrain(%d thread(s)) / faster peer = %.3f\n", t, e / p}'
done
echo "CPU-time throughput (particle-steps per CPU-second of the timed phase)"
declare -A CMED
for c in $CODES; do
  CMED[$c]="$(echo "${CPURATES[$c]}" | median)"
  printf "%-12s %.4g   %s\n" "$c" "${CMED[$c]}" "${CPURATES[$c]}"
done
best_cpu=$(awk -v a="${CMED[liggghts]}" -v b="${CMED[lammps]}" 'BEGIN {print (a > b) ? a : b}')
awk -v e="${CMED[entrain-1t]:-0}" -v p="$best_cpu" 'BEGIN {if (e > 0) printf "ratio per CPU-second entrain(1 thread) / faster peer = %.3f\n", e / p}'
first=$(echo $THREADS | awk '{print $1}')
for t in $THREADS; do
  [ "$t" = "$first" ] && continue
  awk -v a="${MED[entrain-${t}t]}" -v b="${MED[entrain-${first}t]}" -v t="$t" -v f="$first" \
    'BEGIN {printf "speed-up %d threads / %d thread = %.3f\n", t, f, a / b}'
done
