#!/usr/bin/env bash
# Builds (Release) and runs the benchmarks, printing their tables.
#   bash scripts/bench.sh         every benchmark
#   bash scripts/bench.sh pairs   only `rpr pairs` on the 16M ordered chess train pairs: the
#                                 phases (read, mine, pair set, write) at 1 and 2 threads, the
#                                 speed-ups from the same run, and the machine's load
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = pairs ]; then
  cmake --build build --target bench_pairs >/dev/null
  out="$(mktemp -d)"
  echo "## rpr pairs phases, chess train x train (real poses, default indoor overlap)"
  echo "load before: $(uptime)"
  echo
  ./build/bench/bench_pairs --phases data/real_poses chess "$out" 1 2
  echo
  echo "load after: $(uptime)"
  rm -rf "$out"
  exit 0
fi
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
