#!/usr/bin/env bash
# Once the product's Table 2 campaign on the near-bed flow (campaigns/jia-wang-table2.json) is
# complete in data/table2-nearbed: the seed-faithful store, scheme and report move to their -seed
# names and are refitted there (the same values; the report under its new name), and the
# near-bed store takes data/table2, fitted into schemes/entrain-table2.json and
# docs/calibration/table2/ (the "In transition" item of data/table2/README.md). Refuses an
# incomplete store.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD:-build/release}"
calib="$build/calibrate/entrain-calibrate"
[ -d data/table2-nearbed ] || { echo "swap-table2: no data/table2-nearbed" >&2; exit 2; }
[ ! -e data/table2-seed ] || { echo "swap-table2: data/table2-seed exists: swapped already" >&2; exit 2; }
status=$("$calib" status --out data/table2-nearbed 2>&1 | head -1)
echo "$status" | awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^[0-9]+\/[0-9]+$/) { split($i, n, "/"); exit !(n[1] == n[2]) } exit 1 }' \
  || { echo "swap-table2: $status: not complete" >&2; exit 2; }
# The scheme the fit writes must meet the scheme-vs-DEM criteria (scripts/scheme-criteria.awk)
# before it ships. FORCE=1 swaps anyway.
check=$(mktemp -d)
trap 'rm -rf "$check"' EXIT
cp -r data/table2-nearbed "$check/t2"
"$calib" fit --out "$check/t2" >/dev/null
scripts/scheme-criteria.awk "$check/t2/report/fig_scheme_vs_dem.csv" >&2 || [ -n "${FORCE:-}" ] \
  || { echo "swap-table2: the near-bed scheme misses the criteria; nothing moved (FORCE=1 swaps anyway; docs/calibration.md, \"Table 2 on the near-bed flow\", says why and what is to decide)" >&2; exit 3; }
git mv data/table2 data/table2-seed
git mv schemes/entrain-table2.json schemes/entrain-table2-seed.json
git mv docs/calibration/table2 docs/calibration/table2-seed
STORE=data/table2-seed SCHEME=schemes/entrain-table2-seed.json REPORT=docs/calibration/table2-seed \
  scripts/publish-table2.sh -
git mv data/table2-nearbed data/table2
scripts/publish-table2.sh -
echo "swap-table2: done; update the two stores' README.md files and the documents that quote either scheme" >&2
