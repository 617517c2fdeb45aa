#!/usr/bin/env bash
# The accuracy-cost study of docs/accuracy.md: builds entrain-study, runs the presets
# and the one-factor variations on the fixed small case (sand 200 um, no cohesion), and writes
# the CSV, the work-precision plot and the Markdown table under OUT (default out/accuracy-study).
# A killed run resumes where it stopped: rerun the same command.
#   scripts/accuracy-study.sh [OUT] [all]
# Without "all" it runs the presets and the variations towards the quick values (about 25 min
# on a 2-core machine shared with others, docs/accuracy.md); "all" adds the variations towards
# the reference values.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/accuracy-study}"
which="${2:-quick-side}"
build="${ENTRAIN_STUDY_BUILD:-build/release}"
mkdir -p build
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" --target entrain-study
study="$build/calibrate/study/entrain-study"
# The variations the study defines (a knob where the quick preset has the standard's value, as
# the box, has none), towards the quick values or, with "all", to both sides.
side='-quick'
[ "$which" = all ] && side='-\(quick\|ref\)'
variations=$("$study" list | sed -n 's/^ *"name": "\([a-z0-9.-]*'"$side"'\)",\{0,1\}$/\1/p' | paste -sd, -)
configs="quick,standard,production,$variations"
"$study" run --out "$out" --threads "$(nproc)" --progress-interval 30 --configs "$configs"
echo "table: $out/summary.md   CSV: $out/accuracy.csv   plot: $out/work-precision.png" >&2
