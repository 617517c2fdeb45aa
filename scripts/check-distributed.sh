#!/usr/bin/env bash
# Runs one small campaign (tests/calibrate/distributed-campaign.json: the quick preset on 3 beds,
# 6 cases, its box, window and rate runs overridden to the small, short ones of the quick preset
# before it searched thresholds as production does, for speed) three ways and compares every
# result byte for byte:
#   one     one process (2 worker threads)
#   mpi     mpirun -n 4 --oversubscribe (4 ranks for 3 beds: one rank gets none)
#   merged  3 shards (--shard i/3, one directory each, run one after another) + merge
# Each way builds its own beds (its own bed cache), so the beds are compared too, through the
# cases they give. Compared: campaign.json, store.json, every cases/<id>.json and scheme.json,
# with the fields that carry a clock reading or the machine removed (date, wall and CPU seconds,
# host): every other value must be identical. Needs a build configured with -DENTRAIN_MPI=ON.
# Usage: scripts/check-distributed.sh [BUILD_DIR]   (default build/release)
# Writes under ${CHECK_OUT:-out/check-distributed}; exits 1 on the first difference.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build/release}")
cal=$build/calibrate/entrain-calibrate
campaign=tests/calibrate/distributed-campaign.json
out=${CHECK_OUT:-out/check-distributed}
[ -x "$cal" ] || { echo "check-distributed: no $cal (build the entrain-calibrate target)" >&2; exit 2; }
grep -q '^ENTRAIN_MPI:BOOL=ON' "$build/CMakeCache.txt" ||
  { echo "check-distributed: $build is not an MPI build (configure with -DENTRAIN_MPI=ON)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "check-distributed: no mpirun on PATH" >&2; exit 2; }
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$out"; mkdir -p "$out"
quiet=(--no-report --progress-interval 3600)

# timed NAME CMD...: runs CMD, its stderr to $out/NAME.log, and prints its wall time.
timed() {
  local name=$1 t0 t1; shift
  t0=$(date +%s.%N)
  "$@" >"$out/$name.log" 2>&1 || { echo "check-distributed: $name failed:"; tail -20 "$out/$name.log"; exit 1; }
  t1=$(date +%s.%N)
  printf '%-8s %6.1f s wall   %s\n' "$name" "$(echo "$t1 - $t0" | bc)" "$*"
}

timed one "$cal" run "$campaign" --out "$out/one" --threads 2 "${quiet[@]}"
timed mpi mpirun -n 4 --oversubscribe "$cal" run "$campaign" --out "$out/mpi" "${quiet[@]}"
grep -q "rank 3/4" "$out/mpi.log" || { echo "check-distributed: mpirun did not run 4 ranks:"; cat "$out/mpi.log"; exit 1; }
for i in 0 1 2; do
  timed "shard$i" "$cal" run "$campaign" --out "$out/shard$i" --shard "$i/3" --threads 1 "${quiet[@]}"
done
timed merge "$cal" merge --out "$out/merged" "$out/shard0" "$out/shard1" "$out/shard2" --no-report

# Every JSON file of the three result directories (the bed caches aside), clock and machine
# fields removed, written beside the original as FILE.noclock; then cmp of each against `one`.
for way in one mpi merged; do
  (cd "$out/$way" && find . \( -path ./bed-cache -o -path ./report \) -prune -o -name '*.json' -type f -print) |
    while read -r f; do python3 scripts/strip-clock.py "$out/$way/$f" "$out/$way/$f.noclock"; done
done
files=$(cd "$out/one" && find . -path ./bed-cache -prune -o -name '*.json' -type f -print | sort)
cases=$(echo "$files" | grep -c '^./cases/')
for way in mpi merged; do
  other=$(cd "$out/$way" && find . -path ./bed-cache -prune -o -name '*.json' -type f -print | sort)
  [ "$files" = "$other" ] || { echo "check-distributed: $way holds other files than one:"; diff <(echo "$files") <(echo "$other"); exit 1; }
  for f in $files; do
    cmp "$out/one/$f.noclock" "$out/$way/$f.noclock" || { echo "check-distributed: $way/$f differs (clock fields removed)"; exit 1; }
  done
  echo "\$ cmp one/<f> $way/<f>   (clock fields removed) for campaign.json, store.json, scheme.json and $cases cases/*.json: identical"
done
echo "check-distributed: one process, mpirun -n 4 and 3 shards + merge give byte-identical results"
