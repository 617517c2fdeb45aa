#!/usr/bin/env bash
# Runs the same cases with two release builds and compares their outputs byte for byte: the
# check that a restructuring changed no output bit.
#   dem:        the deposit scene's state file at 1 and 2 threads, the bonded smoke scene's state
#   experiment: results.json and events of scenes/experiment/sand-200um.json
#   campaign:   the quick campaign's case files and scheme.json (its provenance timestamp removed)
# Usage: scripts/check-identical.sh OLD_BUILD NEW_BUILD [--quick] [dem|experiment|campaign ...]
#   --quick: the deposit scene runs 20000 steps instead of 100000 (a development check).
# Writes under ${CHECK_OUT:-out/check-identical}/{old,new}; exits 1 on the first difference.
# CHECK_OLD=DIR keeps the old build's outputs in DIR and reuses those of a finished earlier run
# with the same arguments (the old build does not change, so it need not run twice).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 OLD_BUILD NEW_BUILD [--quick] [dem|experiment|campaign ...]" >&2; exit 2; }
old=$(realpath "$1"); new=$(realpath "$2"); shift 2
quick=0; parts=()
for a in "$@"; do
  case "$a" in
    --quick) quick=1 ;;
    dem|experiment|campaign) parts+=("$a") ;;
    *) echo "check-identical: unknown argument '$a' (allowed: --quick dem experiment campaign)" >&2; exit 2 ;;
  esac
done
[ ${#parts[@]} -gt 0 ] || parts=(dem experiment campaign)
out=${CHECK_OUT:-out/check-identical}
old_out=${CHECK_OLD:-}
rm -rf "$out"; mkdir -p "$out"
if [ -n "$old_out" ]; then mkdir -p "$old_out"; old_out=$(realpath "$old_out"); ln -s "$old_out" "$out/old"; fi
steps=100000; [ "$quick" -eq 1 ] && steps=20000

# deposit_scene THREADS DIR: the deposit scene with a state file and no progress.
deposit_scene() {
  python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open("scenes/dem/deposit.json"))
s["threads"] = int(sys.argv[1])
s["outputs"].update({"directory": sys.argv[2], "state_file": "state.bin", "progress": False})
json.dump(s, open(sys.argv[2] + ".json", "w"), indent=1)
PY
}

# same FILE_A FILE_B: cmp, printed as the closing note quotes it.
same() { echo "\$ cmp $1 $2"; cmp "$1" "$2" && echo "  identical"; }
# same_json FILE_A FILE_B: cmp of both with the fields that carry a clock reading removed
# (provenance date, wall and CPU seconds); every other value must be byte-identical.
same_json() {
  local a b
  for f in "$1" "$2"; do
    python3 scripts/strip-clock.py "$f" "$f.noclock"
  done
  echo "\$ cmp $1 $2   (clock fields removed)"; cmp "$1.noclock" "$2.noclock" && echo "  identical"
}

for part in "${parts[@]}"; do
  for side in old new; do
    bin=$old; [ "$side" = new ] && bin=$new
    d="$out/$side"; mkdir -p "$d"
    done_mark="$d/.$part-$steps.done"
    if [ "$side" = old ] && [ -n "$old_out" ] && [ -e "$done_mark" ]; then continue; fi
    if [ "$side" = old ] && [ -n "$old_out" ]; then
      case "$part" in
        dem) rm -rf "$d/deposit-"* "$d/smoke" ;;
        experiment) rm -rf "$d/experiment" "$d/experiment.json" "$d/bed-cache" ;;
        campaign) rm -rf "$d/quick" ;;
      esac
    fi
    case "$part" in
      dem)
        for t in 1 2; do
          deposit_scene "$t" "$d/deposit-$t"
          "$bin/dem/entrain-dem" "$d/deposit-$t.json" --steps "$steps" --quiet >/dev/null
        done
        "$bin/dem/entrain-dem" scenes/dem/smoke.json --out "$d/smoke" --quiet >/dev/null ;;
      experiment)
        # Each side builds its own bed: its cache is its own.
        python3 -c 'import json,sys; s=json.load(open("scenes/experiment/sand-200um.json")); s["cache_dir"]=sys.argv[1]+"/bed-cache"; json.dump(s,open(sys.argv[1]+"/experiment.json","w"),indent=1)' "$d"
        "$bin/dem/entrain-experiment" run "$d/experiment.json" --out "$d/experiment" --quiet >/dev/null ;;
      campaign)
        "$bin/calibrate/entrain-calibrate" run --out "$d/quick" --progress-interval 600 --no-report >/dev/null 2>&1 ;;
    esac
    [ "$side" = old ] && [ -n "$old_out" ] && touch "$done_mark"
  done
  case "$part" in
    dem)
      for t in 1 2; do same "$out/old/deposit-$t/state.bin" "$out/new/deposit-$t/state.bin"; done
      same "$out/old/smoke/state.bin" "$out/new/smoke/state.bin" ;;
    experiment)
      for f in $(cd "$out/old/experiment" && find . -type f -print | sort); do
        case "$f" in
          *.json) same_json "$out/old/experiment/$f" "$out/new/experiment/$f" ;;
          *) same "$out/old/experiment/$f" "$out/new/experiment/$f" ;;
        esac
      done ;;
    campaign)
      for f in $(cd "$out/old/quick" && find . -path ./bed-cache -prune -o -type f -name '*.json' -print | sort); do
        same_json "$out/old/quick/$f" "$out/new/quick/$f"
      done ;;
  esac
done
echo "check-identical: every compared output is byte-identical"
