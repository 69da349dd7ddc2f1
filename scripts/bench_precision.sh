#!/usr/bin/env bash
# Training precision (train.precision): the quick config trained with the backbone's convolutions
# in float and in bfloat16, interleaved, on the default synthetic scene; pairs/s as the trainer
# logs them (steps after the first epoch's image-cache fill), one table. bf16 needs a CPU with
# bfloat16 instructions (AVX512_BF16 or AMX-BF16); elsewhere only fp32 is timed.
#
# usage: scripts/bench_precision.sh [steps (600)] [rounds (2)] [config (configs/quick.yaml)]
#   RPR_BUILD_DIR (default build/; built first unless RPR_NO_BUILD=1) and RPR_BENCH_DATA (default
#   $RPR_BUILD_DIR/bench_data: the default synthetic scene, made on first use).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${RPR_BUILD_DIR:-build}
steps=${1:-600}
rounds=${2:-2}
config=${3:-configs/quick.yaml}
data=${RPR_BENCH_DATA:-$build/bench_data}
if [ "${RPR_NO_BUILD:-0}" != 1 ]; then
  if [ -d "$build" ]; then cmake --build "$build" --target rpr >/dev/null
  else bash scripts/build.sh release >/dev/null; fi
fi
rpr=$build/tools/rpr
scene=$data/synth
[ -f "$scene/synth.yaml" ] || "$rpr" synth --config configs/synth.yaml --out "$scene" --quiet >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
precisions=(fp32 bf16)
if ! "$rpr" train --config "$config" --set dataset.root="$scene" --set train.precision=bf16 \
  --out "$work/probe" --stop-after 1 --quiet >/dev/null 2>"$work/probe.err"; then
  echo "bench_precision.sh: bf16 not timed: $(tail -n 1 "$work/probe.err")" >&2
  precisions=(fp32)
fi
: >"$work/rates"
for round in $(seq "$rounds"); do
  for p in "${precisions[@]}"; do
    run=$work/${p}_$round
    start=$SECONDS
    "$rpr" train --config "$config" --set dataset.root="$scene" --set train.precision="$p" \
      --set validation.mode=none --out "$run" --stop-after "$steps" --quiet >/dev/null
    # Mean rate of the logged windows after the first 100 steps (the image cache fills first).
    awk -F, -v p="$p" -v r="$round" -v s=$((SECONDS - start)) '
      NR > 1 && $1 > 100 { sum += $NF; n++ }
      END { printf "%s,%s,%.1f,%d\n", p, r, sum / n, s }' "$run/log_steps.csv" >>"$work/rates"
  done
done
echo "## Training precision: $config, $steps steps per run, $rounds interleaved rounds, $(nproc) cores"
echo "## CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
echo
echo "| train.precision | round | pairs/s (after step 100) | run s (mining included) |"
echo "|---|---:|---:|---:|"
awk -F, '{ printf "| %s | %s | %s | %s |\n", $1, $2, $3, $4 }' "$work/rates"
awk -F, '{ sum[$1] += $3; n[$1]++ }
  END { if (n["bf16"] > 0 && n["fp32"] > 0)
          printf "\nbf16 / fp32: %.2fx (mean pairs/s %.1f / %.1f)\n",
                 (sum["bf16"] / n["bf16"]) / (sum["fp32"] / n["fp32"]),
                 sum["bf16"] / n["bf16"], sum["fp32"] / n["fp32"] }' "$work/rates"
