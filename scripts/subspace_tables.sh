#!/usr/bin/env bash
# Mines the train x train pairs of every real scene (7-Scenes pose lists with the RGB-camera
# poses, Cambridge dataset_train.txt) with the default overlap options and writes one pair-bin
# table and one subspace-diameter table per dataset to OUT (default runs/subspace).
# The pair files (up to ~1 GB for redkitchen) go to OUT/pairs and are deleted unless KEEP=1.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/subspace}"
rpr=./build/tools/rpr
[ -x "$rpr" ] || bash scripts/build.sh release
mkdir -p "$out/pairs"
seven=()
for scene in chess fire heads office pumpkin redkitchen stairs; do
  "$rpr" pairs -q --out "$out/pairs/$scene" \
    --set dataset.format=pose_list --set "dataset.root=data/real_poses/7scenes/$scene/pgt_dslam" \
    --set "dataset.name=$scene" --set "dataset.train_file=${scene}_train.txt" \
    --set "dataset.test_file=${scene}_test.txt"
  seven+=("$out/pairs/$scene/pairs_train_train.npy")
done
cambridge=()
for scene in GreatCourt KingsCollege OldHospital ShopFacade StMarysChurch Street; do
  "$rpr" pairs -q --out "$out/pairs/$scene" \
    --set dataset.format=cambridge --set "dataset.root=data/real_poses/cambridge/$scene"
  cambridge+=("$out/pairs/$scene/pairs_train_train.npy")
done
"$rpr" pairs stats "${seven[@]}" --out "$out/7scenes"
"$rpr" pairs stats "${cambridge[@]}" --out "$out/cambridge"
if [ "${KEEP:-0}" != 1 ]; then rm -rf "$out/pairs"; fi
echo "tables in $out/7scenes and $out/cambridge"
