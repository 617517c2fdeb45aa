#!/usr/bin/env bash
# The seed's full Table 2 campaign (campaigns/jia-wang-table2.json) with entrain-calibrate.
# Resumable: rerun the same command after an interruption; finished cases are kept.
# Usage: scripts/calibrate-table2.sh [OUT] [extra entrain-calibrate run options]
#   one machine:        scripts/calibrate-table2.sh out/table2
#   job array, shard i: scripts/calibrate-table2.sh out/table2 --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
#                       (shards share OUT on a common file system; the last one to finish fits)
#   MPI:                MPIRUN="mpirun -n 8" scripts/calibrate-table2.sh out/table2   (needs -DENTRAIN_MPI=ON)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/table2}"
shift || true
build="${BUILD:-build/release}"
if [ ! -x "$build/calibrate/entrain-calibrate" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${MPIRUN:+-DENTRAIN_MPI=ON} >/dev/null
  cmake --build "$build" -j"$(nproc)" --target entrain-calibrate
fi
# A fresh machine goes on from the shipped store (data/table2: the finished cases of earlier
# sessions) instead of starting over; scripts/publish-table2.sh copies new cases back.
if [ ! -e "$out" ] && [ -f data/table2/store.json ]; then
  mkdir -p "$out/cases"
  cp data/table2/store.json data/table2/campaign.json "$out/"
  cp data/table2/cases/*.json "$out/cases/" 2>/dev/null || true
  echo "resuming from data/table2 ($(ls "$out/cases" | wc -l) finished cases)" >&2
fi
${MPIRUN:-} "$build/calibrate/entrain-calibrate" run campaigns/jia-wang-table2.json --out "$out" "$@"
echo "scheme: $out/scheme.json   report: $out/report/summary.md" >&2
