#!/usr/bin/env bash
# The main job (README): installs what is missing, builds entrain, and runs the embedded quick
# calibration campaign (real DEM runs, about 4.5 minutes on 2 idle cores). Writes the fitted
# scheme and its report (figures, CSV, Markdown) under OUT (default out/quick).
# Usage: scripts/quick-calibration.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/quick}"
scripts/install-deps.sh
mkdir -p build
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >build/release.configure.log 2>&1 \
  || { cat build/release.configure.log; exit 1; }
cmake --build build/release -j"$(nproc)" --target entrain-calibrate
# `run` resumes a killed run where it stopped, then fits and writes the report.
build/release/calibrate/entrain-calibrate run --out "$out"
echo "scheme: $out/scheme.json   report: $out/report/summary.md" >&2
