#!/usr/bin/env bash
# Regenerates the table of docs/field_metrics.md ("How they move with overlap"): a small
# synthetic scene, a tiny model trained briefly on it, relocalised by rpr reloc, its poses given
# a confidence column (the top-1 retrieval similarity of queries.csv) and scored by rpr score.
# usage: scripts/field_metrics_table.sh [work_dir] (default /tmp/rpr_field_metrics); prints the
# Markdown table. Needs build/tools/rpr (scripts/build.sh release).
set -euo pipefail
cd "$(dirname "$0")/.."
rpr=build/tools/rpr
work="${1:-/tmp/rpr_field_metrics}"
rm -rf "$work" && mkdir -p "$work"
# The scene of the command tests' fixture (tests/app/eval_command_test.cpp): 3 sequences of 16
# frames at 64x48, the middle one the test split.
"$rpr" synth --quiet --config configs/synth_small.yaml --out "$work/scene" --set seed=5 \
  --set synth.sequences=3 --set synth.frames_per_sequence=16 --set "synth.test_sequences=[2]" \
  >/dev/null
cat >"$work/config.yaml" <<YAML
seed: 1
dataset: {root: $work/scene}
train: {min_overlap: 0.2, epochs: 6, lr: 1.0e-3, log_every: 10}
validation: {mode: none}
images:
  train: {width: 64, height: 48, resize_mode: none}
  eval: {width: 64, height: 48, resize_mode: none}
model:
  backbone: {depth: 18, width: 8, stem: light}
  descriptor_dim: 16
  decoder_hidden: [32]
eval: {thresholds: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]}
report: {plots: false}
YAML
"$rpr" train --quiet --config "$work/config.yaml" --out "$work/run" >/dev/null
"$rpr" reloc --quiet --config "$work/config.yaml" --checkpoint "$work/run/checkpoints/last.pt" \
  -k 1 --out "$work/reloc" --no-plots >/dev/null
# poses.txt (name qw qx qy qz tx ty tz) + the similarity of queries.csv (column 5) as confidence.
awk -F, 'NR == FNR { if (FNR > 1) similarity[$2] = $5; next }
         /^#/ { next } { print $0, similarity[$1] }' "$work/reloc/queries.csv" \
  FS=' ' "$work/reloc/poses.txt" >"$work/poses_confidence.txt"
"$rpr" score --quiet --no-plots --config "$work/config.yaml" \
  --predictions "$work/poses_confidence.txt" --out "$work/score" >/dev/null
/usr/bin/python3 - "$work/score/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
keys = ["queries", "avg_median_t", "avg_median_r", "median_vcre_px", "precision_25cm_5deg",
        "precision_vcre_90px", "auc_25cm_5deg", "auc_vcre_90px", "frames_estimated"]
print("| overlap >= | " + " | ".join(f"`{k}`" for k in keys) + " |")
print("|---:|" + "---:|" * len(keys))
for row in m["rows"]:
    e = row["model"]
    cells = [str(row["queries"])] + [
        "n/a" if e[k] is None else f"{e[k]:.3g}" for k in keys[1:]]
    tau = "all" if row["threshold"] == 0 else f'{row["threshold"]:g}'
    print(f"| {tau} | " + " | ".join(cells) + " |")
PY
