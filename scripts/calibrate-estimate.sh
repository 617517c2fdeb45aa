#!/usr/bin/env bash
# Measures the cost of a few real cases of a preset and projects the wall time of a campaign
# (docs/perf/calibrate.md). The sample is one bed per listed diameter at every cohesion level of
# the target (a level's cost depends on the levels before it on the bed: the threshold search
# starts from their thresholds, docs/calibration.md); the projection scales to the other
# diameters and materials by the number of time steps (dt ~ d sqrt(rho_p)).
# Usage: scripts/calibrate-estimate.sh [TARGET_CAMPAIGN] [CORES] [SAMPLE_DIAMETERS_UM]
#   e.g. scripts/calibrate-estimate.sh campaigns/jia-wang-table2.json 2 200
set -euo pipefail
cd "$(dirname "$0")/.."
target="${1:-campaigns/jia-wang-table2.json}"
cores="${2:-2}"
diams="${3:-200}"
build="${BUILD:-build/release}"
exe="$build/calibrate/entrain-calibrate"
if [ ! -x "$exe" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"$(nproc)" --target entrain-calibrate
fi
preset=$(sed -n 's/.*"accuracy": *"\([a-z]*\)".*/\1/p' "$target" | head -1)
preset="${preset:-standard}"
cohesions=$(sed -n 's/.*"cohesions_G": *\[\([^]]*\)\].*/\1/p' "$target" | head -1)
ustar=$(sed -n 's/.*"u_star": *\({[^}]*}\).*/\1/p' "$target" | head -1)
sample="out/estimate-$preset"
mkdir -p out
cat > "out/estimate-$preset.json" <<JSON
{"format": "entrain-campaign", "version": 1, "name": "estimate-$preset",
 "description": "Cost sample of preset $preset for $target",
 "materials": ["sand"], "diameters_um": [$diams], "cohesions_G": [$(echo "$cohesions" | tr -d ' ')],
 "u_star": $ustar, "repeats": 1, "seed": 2026, "accuracy": "$preset",
 "fit": {"bootstrap_replicates": 100}}
JSON
"$exe" run "out/estimate-$preset.json" --out "$sample" --threads "$cores" --no-report || true
"$exe" estimate --out "$sample" --target "$target" --cores "$cores"
