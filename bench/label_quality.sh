#!/usr/bin/env bash
# Label quality on synthetic walks with ground truth: for each seed, simulate a
# walk (stops, turns in place, a backward step are in every random script),
# process it, and score the default and paper presets against the simulator's
# actions. Prints one row per seed and preset, then the mean.
# Usage: bench/label_quality.sh [egonav] [out_dir] [seeds...]
#   env: SIZE (default 1280x720), FPS (60), DURATION (30), FEATURES (orb), STYLE (handheld),
#        PRESETS ("default paper"; head-worn walks: STYLE=head PRESETS="head-worn default")
set -euo pipefail
egonav="${1:-build/app/egonav}"
out="${2:-/tmp/egonav-label-quality}"
shift 2 || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4)
size="${SIZE:-1280x720}"; fps="${FPS:-60}"; duration="${DURATION:-30}"; features="${FEATURES:-orb}"
style="${STYLE:-handheld}"
read -r -a presets <<< "${PRESETS:-default paper}"
mkdir -p "$out"
printf "%-6s %-10s %9s %8s %9s %8s %6s\n" seed preset accuracy seg_f1 onset_med missed flips
for seed in "${seeds[@]}"; do
  walk="$out/walk$seed"; session="$out/session$seed-$features"
  [ -f "$walk/actions.csv" ] || "$egonav" sim walk -o "$walk" --size "$size" --fps "$fps" \
      --duration "$duration" --seed "$seed" --style "$style" -q --overwrite > /dev/null
  [ -f "$session/session.json" ] || "$egonav" process "$walk/video.mp4" -o "$session" \
      --features "$features" -q --overwrite > /dev/null
  for preset in "${presets[@]}"; do
    "$egonav" eval labels "$session" --ground-truth "$walk" --preset "$preset" --json > "$out/eval$seed-$features-$preset.json"
    python3 - "$out/eval$seed-$features-$preset.json" "$seed" "$preset" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
t = e["detail"]["turn_onsets"]
print("%-6s %-10s %8.1f%% %8.3f %9s %8s %6d" % (sys.argv[2], sys.argv[3], 100 * e["accuracy"], e["segment_f1"],
      e["turn_onset_latency_frames"], t.get("missed", "-"), e["detail"]["sign_flips"]))
PY
  done
done
python3 - "$out" "$features" "${presets[@]}" <<'PY'
import glob, json, sys
for preset in sys.argv[3:]:
    files = glob.glob("%s/eval*-%s-%s.json" % (sys.argv[1], sys.argv[2], preset))
    acc = [json.load(open(f))["accuracy"] for f in files]
    if acc:
        print("mean %-10s accuracy %.1f%% over %d walks" % (preset, 100 * sum(acc) / len(acc), len(acc)))
PY
