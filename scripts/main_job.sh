#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages, builds rpr, and runs the whole
# pipeline on the embedded default, a synthetic scene (issue 5):
#   synthesize the default scene -> train the quick config (pairs mined inside rpr train)
#   -> evaluate across overlap thresholds 0.1 .. 0.9 against the naive model -> relocalize the
#   test images -> cross-scene generalization on two more synthetic rooms -> report.
# usage: scripts/main_job.sh [OUT_DIR]   (default runs/main; a rerun replaces what it made there)
#   RPR_BUILD_DIR=DIR: use the rpr already built in DIR instead of building build/ (developers)
# Within 15 minutes on 2 free cores of an AMD EPYC with AVX-512 after the build (610 s, 427 s of
# it training the quick config's 14 epochs, 123 s the generalize stage with the correlation-decoder
# multi-room model; 604 s there with 8 epochs before the heap and BLAS settings of util/allocator.h
# and util/blas_threads.h); on a 2.6 GHz Intel Xeon, slower per core, 970 s in float and 833 s
# with the quick config's train.precision: auto (bfloat16 convolutions on its AMX; docs/results.md); the
# build itself is longer on a clean machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build_dir="${RPR_BUILD_DIR:-build}"
if [ "$build_dir" = build ]; then bash scripts/build.sh release; fi
rpr="./$build_dir/tools/rpr"
out="${1:-runs/main}"
mkdir -p "$out"
# The stages' own outputs (a rerun trains again rather than resuming an earlier run).
rm -rf "$out/train" "$out/eval" "$out/reloc" "$out/generalize" "$out/score_reloc" \
  "$out/score_retrieval" "$out/compare"
start=$SECONDS
stage() { echo; echo "== main job: $1 ($((SECONDS - start)) s so far)"; }

stage "synthesize the default scene"
"$rpr" synth --config configs/synth.yaml --out "$out/synth_s1" --force

stage "train the quick config"
"$rpr" train --config configs/quick.yaml --set dataset.root="$out/synth_s1" --out "$out/train"
config="$out/train/config.yaml"
checkpoint="$out/train/checkpoints/best.pt"

stage "evaluate across overlap thresholds"
"$rpr" eval --config "$config" --checkpoint "$checkpoint" --out "$out/eval"

stage "relocalize the test images"
"$rpr" reloc --config "$config" --checkpoint "$checkpoint" --out "$out/reloc"

stage "score the relocalization's poses with the overlap-aware protocol; the protocol card"
"$rpr" score --config "$config" --predictions "$out/reloc/poses.txt" --out "$out/score_reloc"
"$rpr" score --config "$config" --predictions "$out/reloc/poses_retrieval.txt" \
  --out "$out/score_retrieval"
"$rpr" compare "$out/score_reloc" "$out/score_retrieval" --names model,retrieval_only \
  --with-baselines --out "$out/compare"

stage "cross-scene generalization (the trained model and the shipped multi-room model on three rooms)"
# The two extra rooms have 20 camera paths instead of 40 (half the rendering; plenty of test x
# train pairs for a transfer check).
"$rpr" generalize --config "$config" --out "$out/generalize" \
  --set generalize.synth_seeds="[2, 3]" --set generalize.scene_dir="$out/generalize_scenes" \
  --set synth.sequences=20 \
  --set generalize.checkpoints.synth_s1="$checkpoint" \
  --set generalize.models.synth_multiroom=models/synth_multiroom.pt

cat > "$out/README.md" <<EOF
# rpr main job

The default synthetic scene, the quick config trained on it, and its evaluation
($((SECONDS - start)) s after the build).

- scene: \`synth_s1/\` (previews in \`synth_s1/preview/\`)
- training run: \`train/\` (config.yaml, log_epochs.csv, log_steps.csv, checkpoints/)
- relative pose evaluation across overlap thresholds: [eval/report.md](eval/report.md)
- relocalization: [reloc/report.md](reloc/report.md)
- rpr reloc's poses scored by rpr score: [score_reloc/report.md](score_reloc/report.md),
  retrieval only: [score_retrieval/report.md](score_retrieval/report.md)
- the protocol card (model vs retrieval only vs naive vs closest map frame per threshold):
  [compare/report.md](compare/report.md)
- cross-scene generalization: [generalize/report.md](generalize/report.md)

Every report also exists as a self-contained report.html.
EOF
echo
echo "main job done in $((SECONDS - start)) s (after the build); results in $out/"
echo "  evaluation report:     $out/eval/report.md"
echo "  relocalization report: $out/reloc/report.md"
echo "  scored reloc poses:    $out/score_reloc/report.md"
echo "  protocol card:         $out/compare/report.md"
echo "  generalization report: $out/generalize/report.md"
echo "  index:                 $out/README.md"
