#!/usr/bin/env bash
# Builds (Release) and runs the benchmarks, printing their tables.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release >/dev/null
echo "## Pair mining (real 7-Scenes train poses, default indoor overlap, $(nproc) cores)"
echo
./build/bench/bench_pairs data/real_poses chess redkitchen
echo
echo "## Synthetic rendering (rpr synth)"
./build/bench/bench_synth
echo
echo "## Pair loader"
./build/bench/bench_loader
echo
echo "## Retrieval"
./build/bench/bench_retrieval
if [ -x ./build/bench/bench_model ]; then
  echo
  echo "## Model compute (in-memory tensors)"
  ./build/bench/bench_model
fi
if [ -x ./build/bench/bench_eval ]; then
  echo
  echo "## Evaluation: pose decoder on cached descriptors"
  ./build/bench/bench_eval
fi
if [ -x ./build/bench/bench_train ]; then
  echo
  echo "## Training throughput vs the PyTorch peer"
  RPR_NO_BUILD=1 bash scripts/bench_train.sh "$(nproc)" 30
fi
