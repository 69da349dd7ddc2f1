#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages, builds rpr, and runs the main
# job on its default input. Today the main job is pair mining + pair statistics on the real
# 7-Scenes heads poses (train x train and train x test), written to runs/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh release
out="${1:-runs/main}"
./build/tools/rpr pairs --config configs/heads.yaml --out "$out"
./build/tools/rpr pairs --config configs/heads.yaml --out "$out" --query-split test
./build/tools/rpr pairs stats "$out/pairs_train_train.npy" "$out/pairs_train_test.npy" --out "$out"
echo
echo "main job done: pair files, pair statistics and the resolved config are in $out/"
