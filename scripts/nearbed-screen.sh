#!/usr/bin/env bash
# The near-bed flow screening (docs/nearbed-flow.md): cohesionless thresholds of one
# bed per diameter under each wall law and gust option, production preset. Resumable: rerun the
# same command. Usage: scripts/nearbed-screen.sh [OUT_DIR] [OPTION...]  (default out/nearbed)
# STUDY=select runs the selection study's campaigns instead (select-<option>-<material>.json:
# three beds at sand 100-1000 um and snow 200, 300, 600 um).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/nearbed}; shift || true
options=("$@")
[ ${#options[@]} -gt 0 ] || options=(vd-gusts cj seed vd cj-gusts seed-gusts)
cal=${CAL:-build/release/calibrate/entrain-calibrate}
study=${STUDY:-screen}
mkdir -p "$out"
for o in "${options[@]}"; do
  for m in sand snow; do
    # A threshold-only study determines no rate law, so its fit ends with "xi is undetermined":
    # the cases are what it is for; a case that failed is retried by the next run.
    "$cal" run "campaigns/studies/nearbed/$study-$o-$m.json" --out "$out/$study-$o-$m" \
      --bed-cache "$out/bed-cache" --threads "${THREADS:-2}" --no-report || true
  done
done
