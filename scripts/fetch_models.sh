#!/usr/bin/env bash
# Fetches the pose estimator's models (MediaPipe Pose, Apache-2.0) from the npm registry into a cache outside
# the clone, checks the package's checksum, and unpacks the .tflite files there. Idempotent. The cache is
# $MARIONETTE_MODELS, default ~/.cache/marionette/models; `marionette capture` looks there too.
set -euo pipefail
package="@mediapipe/pose"
version="0.5.1675469404"
sha256="8bb349a7b3a3ba699df23be804ddd3b3eab810b50b15406894be257859388a84"
cache="${MARIONETTE_MODELS:-$HOME/.cache/marionette/models}"
target="$cache/mediapipe-pose-$version"
models=(pose_landmark_lite.tflite pose_landmark_full.tflite pose_landmark_heavy.tflite pose_detection.tflite)

complete=1
for m in "${models[@]}"; do [ -s "$target/$m" ] || complete=0; done
[ "$complete" = 1 ] && exit 0

mkdir -p "$cache"
work="$(mktemp -d "$cache/fetch.XXXXXX")"
trap 'rm -rf "$work"' EXIT
echo "setup: fetching $package@$version from the npm registry into $target"
(cd "$work" && npm pack --silent "$package@$version" >/dev/null)
tarball="$work/mediapipe-pose-$version.tgz"
echo "$sha256  $tarball" | sha256sum --check --quiet
tar -xzf "$tarball" -C "$work"
mkdir -p "$work/models"
cp "$work"/package/pose_landmark_{lite,full,heavy}.tflite "$work/models/"
# The person detector ships as the web solution's packed file system, which holds that one file whole.
cp "$work/package/pose_solution_packed_assets.data" "$work/models/pose_detection.tflite"
chmod -R u+rw "$work/models"
rm -rf "$target"
mv "$work/models" "$target"
echo "setup: models in $target"
