#!/usr/bin/env bash
# The two threshold definitions side by side (docs/nearbed-flow.md, "Threshold definitions"):
# the seed's first take-off within the window at three windows (0.05, 0.1, 0.2 s) and two box
# areas (40 d x 20 d, 80 d x 40 d), and the rate runs at six absolute u* in each box from which
# the rate-defined threshold is read. Sand 200 um, bed r0, production preset, the seed's wind, then
# the Christoffersen-Jonsson law with gusts (WITH_GUSTS=0 leaves it out).
# Resumable (each campaign's store). Usage: scripts/threshold-definition-study.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/threshold-definition}
cal=${CAL:-build/release/calibrate/entrain-calibrate}
run() { "$cal" run "campaigns/studies/threshold-definition/$1.json" --out "$out/$1" --bed-cache "$out/bed-cache" \
          --threads 1 --no-report --progress-interval 60 || true; }
# Two chains, one per core: the small box, then the large one's cheaper windows.
( for w in 0.1 0.05 0.2; do run "seed-40x20-w$w"; done; run seed-80x40-w0.05 ) &
( run seed-80x40-w0.1; run seed-80x40-w0.2 ) &
wait
[ "${WITH_GUSTS:-1}" = 1 ] || exit 0
# The screening's closest option (docs/nearbed-flow.md, "Screening"), whose gusts give a
# stationary rate below the mean-flow threshold if any option does.
( for w in 0.1 0.05 0.2; do run "cj-gusts-40x20-w$w"; done ) &
( run cj-gusts-80x40-w0.1 ) &
wait
