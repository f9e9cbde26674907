#!/usr/bin/env bash
# Missing markers on the Bandai styles (../shared/data/bvh/bandai-styles): per style, priors learned on its
# clips but walk_002, then walk_002 solved from its hips, head, hands and feet alone, without a prior, with the
# style's PCA and GPLVM priors, and with the PCA and GPLVM of another style ("normal"; "proud" for normal itself).
# Prints the README's table: MPJPE (cm, the body's 21 joints, the mean over all frames) and ms per frame, then
# the mean of each column over the styles.
# Usage: scripts/evaluate_style_ik.sh [BUILD_DIR]   (default build/release)
# FOLD=validation holds out walk_001 instead (priors learned without it, solved from walk_002's first frame),
# FOLD=validation-both also leaves walk_002 out of training: the folds defaults are chosen on, so that walk_002
# stays unseen. GPLVM_OPTIONS (e.g. "--parts whole") go to every GPLVM's `prior learn`, IK_OPTIONS (e.g.
# "--prior-weight 2") to every `ik`.
set -euo pipefail
cd "$(dirname "$0")/.."
marionette="${1:-build/release}/marionette"
data="${MARIONETTE_DATA_DIR:-../shared/data}/bvh/bandai-styles"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
styles=$(ls "$data" | sed -n 's/^dataset-1_walk_\(.*\)_002\.bvh$/\1/p')
fold="${FOLD:-test}"
case "$fold" in
  test) held=002 start_take=001 unseen=002 ;;
  validation) held=001 start_take=002 unseen=001 ;;
  validation-both) held=001 start_take=002 unseen='00[12]' ;;
  *) echo "FOLD must be test, validation or validation-both, found $fold" >&2; exit 2 ;;
esac
markers=Hips,Head,Hand_L,Hand_R,Foot_L,Foot_R
field() { python3 -c "import json,sys; print(round(json.load(sys.stdin)['$1'], ${2:-2}))"; }
for style in $styles; do
  training=$(ls "$data"/dataset-1_*_"$style"_*.bvh | grep -v "_walk_${style}_${unseen}.bvh")
  for model in pca gplvm; do
    options=""
    [ "$model" = gplvm ] && options="${GPLVM_OPTIONS:-}"
    # shellcheck disable=SC2086
    "$marionette" prior learn $training --model "$model" --style "$style" $options --out "$work/$style.$model.json" \
      >"$work/$style.$model.learn" 2>/dev/null
  done
done
echo "| style | no prior | PCA | PCA of another style | GPLVM | GPLVM of another style | GPLVM ms/frame |"
echo "|---|---|---|---|---|---|---|"
for style in $styles; do
  clip="$data/dataset-1_walk_${style}_${held}.bvh"
  start="$data/dataset-1_walk_${style}_${start_take}.bvh"  # the first frame starts from another clip's first frame
  other=normal
  [ "$style" = normal ] && other=proud
  # shellcheck disable=SC2086
  solve() { "$marionette" ik "$start" --effectors-from "$clip" --effectors "$markers" ${IK_OPTIONS:-} "$@" --out "$work/out.bvh"; }
  none=$(solve | field mpjpe)
  pca=$(solve --prior "$work/$style.pca.json" | field mpjpe)
  gplvm_json=$(solve --prior "$work/$style.gplvm.json")
  gplvm=$(echo "$gplvm_json" | field mpjpe)
  ms=$(echo "$gplvm_json" | field milliseconds_per_frame 1)
  pca_cross=$(solve --prior "$work/$other.pca.json" | field mpjpe)
  cross=$(solve --prior "$work/$other.gplvm.json" | field mpjpe)
  echo "| $style | $none | $pca | $pca_cross ($other) | $gplvm | $cross ($other) | $ms |"
  echo "$none $pca $pca_cross $gplvm $cross" >>"$work/figures"
done
python3 -c "import sys; rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
print('| mean | ' + ' | '.join(str(round(sum(c) / len(c), 2)) for c in zip(*rows)) + ' | |')" "$work/figures"
