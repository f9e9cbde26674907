#!/usr/bin/env bash
# Markerless capture on renders of the built-in character, where the true joints are known: per clip and
# camera, frames rendered at 640x480 (`marionette render --frames --yaw --pitch`), captured onto builtin: with
# the landmark model MODEL (default full), and the 12 limb joints' PA-MPJPE against the clip that was rendered
# (`capture --truth`). Prints the README's table (mm; builtin: is in centimetres).
# Usage: scripts/evaluate_capture.sh [BUILD_DIR] [MODEL] [FRAMES]   (default build/release full 90)
set -euo pipefail
cd "$(dirname "$0")/.."
marionette="${1:-build/release}/marionette"
model="${2:-full}"
frames="${3:-90}"
data="${MARIONETTE_DATA_DIR:-../shared/data}/bvh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
clips=("$data/bandai-locomotion/dataset-2_walk_normal_001.bvh" "$data/bandai-locomotion/dataset-2_run_normal_001.bvh"
       "$data/bandai-styles/dataset-1_walk-back_happy_001.bvh" "$data/bandai-standing/$(ls "$data/bandai-standing" | head -1)"
       "$data/cmu/$(ls "$data/cmu" | head -1)")
cameras=("0 0" "60 0" "120 0" "30 30")
field() { python3 -c "import json,sys; d=json.load(sys.stdin); print($1)"; }
echo "| clip | camera (yaw, pitch) | frames with a person | PA-MPJPE mm (mean) | median | ms per frame (estimate + fit) |"
echo "|---|---|---|---|---|---|"
for clip in "${clips[@]}"; do
  # About 30 frames a second whatever the clip's rate (CMU's is 120). A clip retargeted onto builtin: is
  # keyframed, and render --frames counts a keyframed clip's frames at 30 a second (kKeyframedClipFps): every
  # frame then. A clip of the rig's own channels counts its own frames: every step-th of them.
  read -r step fps < <("$marionette" info builtin: --clip-file "$clip" --json 2>/dev/null | python3 -c "import json, re, sys
if json.load(sys.stdin)['clips'][0]['keyframed']: print(1, 30.0); sys.exit()
r = 1 / float(re.search(r'Frame Time:\s*([0-9.eE+-]+)', open(sys.argv[1]).read()).group(1)); s = max(1, round(r / 30)); print(s, r / s)" "$clip")
  for camera in "${cameras[@]}"; do
    read -r yaw pitch <<<"$camera"
    name="$(basename "$clip" .bvh)_${yaw}_${pitch}"
    mkdir -p "$work/$name"
    "$marionette" render builtin: --clip-file "$clip" --frames "0:$((frames * step - 1)):$step" --yaw "$yaw" --pitch "$pitch" \
      --size 640x480 --out "$work/$name/f_%04d.png" >/dev/null 2>&1
    # --fov: the renderer's camera (OrbitCamera::fov_y, 0.6 rad).
    summary=$("$marionette" capture "$work/$name" --fps "$fps" --fov 34.38 --model "$model" --truth "$clip" --out "$work/$name.bvh" \
      2>/dev/null)
    echo "| $(basename "$clip" .bvh) | $yaw, $pitch | $(echo "$summary" | field "f\"{d['frames_with_person']}/{d['frames']}\"") |" \
      "$(echo "$summary" | field "round(10 * d['truth']['pa_mpjpe'], 1)") |" \
      "$(echo "$summary" | field "round(10 * d['truth']['pa_mpjpe_median'], 1)") |" \
      "$(echo "$summary" | field "round(d['ms_per_frame']['estimate'] + d['ms_per_frame']['fit'], 1)") |"
  done
done
