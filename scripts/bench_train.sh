#!/usr/bin/env bash
# Training throughput (issues 4 and 10), one table: pairs/s of the C++ trainer end to end (loader
# included), of C++ pure compute (forward + backward + Adam on in-memory tensors) and of the
# PyTorch Python peer (tools/bench_peer_pytorch.py, Debian's python3-torch/torchvision) on the
# same synthetic scene, pairs, batch and threads, for ResNet-18 at 224x224 (batch 8) and the quick
# config's model (ResNet-18 width 16, light stem, 96x72, batch 32). The peer runs twice: as a
# PyTorch user writes it, and "tuned" with the process settings rpr applies itself (OpenBLAS on
# one thread, glibc malloc keeping freed memory: util/blas_threads.h, util/allocator.h), so the
# table separates what those settings buy from what the C++ trainer does.
#
# usage: scripts/bench_train.sh [threads (2)] [steps (30)]
#   The ResNet-18 preset times `steps` steps, the quick preset 4 x steps, after 2 warm-up steps.
#   RPR_CHANNELS_LAST (default auto) is the C++ side's train.channels_last (true, false, auto:
#   NHWC on AVX-512 CPUs, NCHW elsewhere); the table's layout column says what it ran.
#   RPR_BUILD_DIR (default build/; built first unless RPR_NO_BUILD=1) and RPR_BENCH_DATA (default
#   $RPR_BUILD_DIR/bench_data: the default synthetic scene and its pairs, made on first use).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${RPR_BUILD_DIR:-build}
threads=${1:-2}
steps=${2:-30}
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
"$build/bench/bench_train" "$scene" "$pairs" "$threads" "$steps" resnet18_224,quick \
  "${RPR_CHANNELS_LAST:-auto}" >>"$results"
peer() {  # preset steps label [env...]
  local preset=$1 n=$2 label=$3
  shift 3
  env "$@" /usr/bin/python3 tools/bench_peer_pytorch.py --scene "$scene" --pairs "$pairs" \
    --threads "$threads" --workers "$threads" --steps "$n" --presets "$preset" |
    sed "s/,python_/,${label}_/" >>"$results" || echo "bench_train.sh: the PyTorch peer failed" >&2
}
tuned=(OPENBLAS_NUM_THREADS=1 MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1073741824
  MALLOC_TOP_PAD_=67108864)
for preset in resnet18_224 quick; do
  n=$steps
  [ "$preset" = quick ] && n=$((4 * steps))
  peer "$preset" "$n" python
  peer "$preset" "$n" tuned "${tuned[@]}"
done

grep -E "^[a-z0-9_]+,(cpp|python|tuned)_" "$results" >&2
echo "## Training throughput ($threads threads; timed steps: ResNet-18 $steps, quick $((4 * steps)), after 2 warm-up steps; $(nproc) cores)"
echo
awk -F, '
  $2 == "layout" { layout[$1] = $3; next }
  !/^[a-z0-9_]+,(cpp|python|tuned)_[a-z0-9]+,/ { next }
  { rate[$1 "," $2] = $3; params[$1 "," $2] = $4; if (!($1 in seen)) { seen[$1] = 1; order[++n] = $1 } }
  END {
    label["resnet18_224"] = "ResNet-18, 224x224, batch 8"
    label["quick"] = "quick config: ResNet-18 w16 light stem, 96x72, batch 32"
    print "| model | C++ end to end (pairs/s) | C++ pure compute (pairs/s) | PyTorch peer end to end (pairs/s) | peer compute (pairs/s) | tuned peer end to end (pairs/s) | tuned peer compute (pairs/s) | C++ / peer | C++ / tuned peer | C++ e2e / compute | C++ layout | parameters C++ / peer |"
    print "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
    for (i = 1; i <= n; ++i) {
      p = order[i]; e = rate[p ",cpp_e2e"]; c = rate[p ",cpp_compute"]; y = rate[p ",python_e2e"]; yc = rate[p ",python_compute"]
      u = rate[p ",tuned_e2e"]; uc = rate[p ",tuned_compute"]
      printf "| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2fx | %.2fx | %.0f%% | %s | %s / %s |\n", label[p], e, c, y, yc, u, uc, e / y, e / u, 100 * e / c, layout[p], params[p ",cpp_e2e"], params[p ",python_e2e"]
    }
  }' "$results"
