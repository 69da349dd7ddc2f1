#!/usr/bin/env bash
# Builds (Release) and runs the benchmarks, printing their tables.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release >/dev/null
echo "## Pair mining (real 7-Scenes train poses, default indoor overlap, $(nproc) cores)"
echo
./build/bench/bench_pairs data/real_poses chess redkitchen
