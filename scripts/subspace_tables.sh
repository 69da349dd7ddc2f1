#!/usr/bin/env bash
# Mines the train x train pairs of every real scene (7-Scenes pose lists with the RGB-camera
# poses, Cambridge dataset_train.txt) with the paper-calibrated overlap overlays
# (configs/overlap/paper_7scenes.yaml, paper_cambridge.yaml; OVERLAY=default uses rpr's
# defaults instead) and writes, per dataset, the pair-bin table, the subspace-diameter table and
# the ratio table against the published diameters (data/paper/subspace_diameter.csv: seven of
# the thirteen scenes; the others are listed with rpr's values only) to OUT (default
# runs/subspace), printing all three.
# The pair files (up to ~1 GB for redkitchen) go to OUT/pairs and are deleted unless KEEP=1.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/subspace}"
rpr=./build/tools/rpr
target=data/paper/subspace_diameter.csv
[ -x "$rpr" ] || bash scripts/build.sh release
overlay_args() {  # the --config of a dataset family, or none with OVERLAY=default
  if [ "${OVERLAY:-paper}" = default ]; then return; fi
  echo "--config configs/overlap/paper_$1.yaml"
}
mkdir -p "$out/pairs"
seven=()
for scene in chess fire heads office pumpkin redkitchen stairs; do
  # shellcheck disable=SC2046
  "$rpr" pairs -q --out "$out/pairs/$scene" $(overlay_args 7scenes) \
    --set dataset.format=pose_list --set "dataset.root=data/real_poses/7scenes/$scene/pgt_dslam" \
    --set "dataset.name=$scene" --set "dataset.train_file=${scene}_train.txt" \
    --set "dataset.test_file=${scene}_test.txt"
  seven+=("$out/pairs/$scene/pairs_train_train.npy")
done
cambridge=()
for scene in GreatCourt KingsCollege OldHospital ShopFacade StMarysChurch Street; do
  # shellcheck disable=SC2046
  "$rpr" pairs -q --out "$out/pairs/$scene" $(overlay_args cambridge) \
    --set dataset.format=cambridge --set "dataset.root=data/real_poses/cambridge/$scene"
  cambridge+=("$out/pairs/$scene/pairs_train_train.npy")
done
echo "## 7-Scenes (overlay: ${OVERLAY:-paper})"
"$rpr" pairs stats "${seven[@]}" --target "$target" --out "$out/7scenes"
echo
echo "## Cambridge Landmarks (overlay: ${OVERLAY:-paper})"
"$rpr" pairs stats "${cambridge[@]}" --target "$target" --out "$out/cambridge"
if [ "${KEEP:-0}" != 1 ]; then rm -rf "$out/pairs"; fi
echo "tables in $out/7scenes and $out/cambridge (pair_bins, subspace_diameter, target_ratio)"
