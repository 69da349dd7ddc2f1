#!/usr/bin/env bash
# Training throughput (issue 4), one table: pairs/s of the C++ trainer end to end (loader
# included), of C++ pure compute (forward + backward + Adam on in-memory tensors) and of the
# PyTorch Python peer (tools/bench_peer_pytorch.py, Debian's python3-torch/torchvision) on the
# same synthetic scene, pairs, batch and threads, for ResNet-18 at 224x224 (batch 8) and the quick
# config's model (ResNet-18 width 16, light stem, 96x72, batch 32).
#
# usage: scripts/bench_train.sh [threads (2)] [steps (10)]
#   RPR_BUILD_DIR (default build/; built first unless RPR_NO_BUILD=1) and RPR_BENCH_DATA (default
#   $RPR_BUILD_DIR/bench_data: the default synthetic scene and its pairs, made on first use).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${RPR_BUILD_DIR:-build}
threads=${1:-2}
steps=${2:-10}
data=${RPR_BENCH_DATA:-$build/bench_data}
if [ "${RPR_NO_BUILD:-0}" != 1 ]; then
  if [ -d "$build" ]; then cmake --build "$build" --target rpr bench_train >/dev/null
  else bash scripts/build.sh release >/dev/null; fi
fi
rpr=$build/tools/rpr
scene=$data/synth
pairs=$data/pairs/pairs_train_train.npy
[ -f "$scene/synth.yaml" ] || "$rpr" synth --config configs/synth.yaml --out "$scene" --quiet >/dev/null
[ -f "$pairs" ] || "$rpr" pairs --set dataset.root="$scene" --set pairs.min_score=0.3 \
  --out "$data/pairs" --quiet >/dev/null

results=$(mktemp)
trap 'rm -f "$results"' EXIT
"$build/bench/bench_train" "$scene" "$pairs" "$threads" "$steps" >>"$results"
/usr/bin/python3 tools/bench_peer_pytorch.py --scene "$scene" --pairs "$pairs" --threads "$threads" \
  --workers "$threads" --steps "$steps" >>"$results" || echo "bench_train.sh: the PyTorch peer failed" >&2

grep -E "^[a-z0-9_]+,(cpp|python)_" "$results" >&2
echo "## Training throughput ($threads threads, $steps timed steps after 2 warm-up steps, $(nproc) cores)"
echo
awk -F, '
  !/^[a-z0-9_]+,(cpp|python)_[a-z0-9]+,/ { next }
  { rate[$1 "," $2] = $3; params[$1 "," $2] = $4; if (!($1 in seen)) { seen[$1] = 1; order[++n] = $1 } }
  END {
    label["resnet18_224"] = "ResNet-18, 224x224, batch 8"
    label["quick"] = "quick config: ResNet-18 w16 light stem, 96x72, batch 32"
    print "| model | C++ end to end (pairs/s) | C++ pure compute (pairs/s) | PyTorch peer end to end (pairs/s) | peer compute (pairs/s) | C++ / peer | C++ e2e / compute | parameters C++ / peer |"
    print "|---|---:|---:|---:|---:|---:|---:|---|"
    for (i = 1; i <= n; ++i) {
      p = order[i]; e = rate[p ",cpp_e2e"]; c = rate[p ",cpp_compute"]; y = rate[p ",python_e2e"]; yc = rate[p ",python_compute"]
      printf "| %s | %.2f | %.2f | %.2f | %.2f | %.2fx | %.0f%% | %s / %s |\n", label[p], e, c, y, yc, e / y, 100 * e / c, params[p ",cpp_e2e"], params[p ",python_e2e"]
    }
  }' "$results"
