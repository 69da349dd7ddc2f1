#!/usr/bin/env bash
# The shipped multi-room model (issue 10), reproduced and measured on rooms it never saw:
#   1. render the training corpus: 24 rooms, seeds 1001 .. 1024, 12 camera paths each
#      (runs/corpus), and 48 more, seeds 1025 .. 1072, 6 paths each (runs/corpus2 and
#      runs/corpus3); resumable;
#   2. train configs/multiroom.yaml on them (runs/multiroom; two data-parallel processes) and
#      export the model alone (runs/multiroom/model.pt, as models/synth_multiroom.pt);
#   3. render the held-out rooms: three corpus-style rooms with seeds no training room used
#      (9001 .. 9003, runs/heldout; RPR_HELDOUT_ROOMS=N: 9001 .. 9000+N, runs/heldout_N) and
#      the default-style rooms of seeds 1, 2 and 3 (the main job's rooms, runs/heldout_default);
#   4. rpr eval the checkpoint on each held-out room (each against that room's own naive model)
#      and print MASE t / R at every overlap threshold >= 0.3.
# usage: scripts/multiroom.sh [CHECKPOINT [CONFIG]]
#   CHECKPOINT given (e.g. models/synth_multiroom.pt): skip steps 1 and 2 and evaluate it with
#   CONFIG (default: the .yaml beside it of the same name, else its run's config.yaml, else
#   configs/multiroom.yaml).
#   RPR_EVAL_OUT: where the evaluations go (default runs/heldout_eval).
#   RPR_HELDOUT_ROOMS: how many corpus-style held-out rooms (default 3; each about 25 s to render
#     and 30 s to evaluate on 2 cores).
#   RPR_BUILD_DIR: an rpr already built there (default: build/, built first).
#   RPR_EVAL_SET: extra key=value settings of every rpr eval, space-separated
#     (e.g. "eval.decode_batch=4096").
# Steps 1 and 2 take about 70 minutes on 2 cores (render 11-22, train 56); steps 3 and 4 about 5.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${RPR_BUILD_DIR:-build}
if [ -z "${RPR_BUILD_DIR:-}" ]; then bash scripts/build.sh release >/dev/null; fi
rpr="./$build/tools/rpr"
checkpoint=${1:-}
config=${2:-}
if [ -z "$config" ]; then
  config=configs/multiroom.yaml
  if [ -n "$checkpoint" ] && [ -f "${checkpoint%.pt}.yaml" ]; then config=${checkpoint%.pt}.yaml
  elif [ -n "$checkpoint" ] && [ -f "$(dirname "$(dirname "$checkpoint")")/config.yaml" ]; then
    config=$(dirname "$(dirname "$checkpoint")")/config.yaml
  fi
fi
eval_out=${RPR_EVAL_OUT:-runs/heldout_eval}
extra=()
for setting in ${RPR_EVAL_SET:-}; do extra+=(--set "$setting"); done
if [ -z "$checkpoint" ]; then
  "$rpr" synth --config configs/synth.yaml --rooms 24 --set seed=1001 --set synth.sequences=12 \
    --out runs/corpus
  "$rpr" synth --config configs/synth.yaml --rooms 24 --set seed=1025 --set synth.sequences=6 \
    --out runs/corpus2
  "$rpr" synth --config configs/synth.yaml --rooms 24 --set seed=1049 --set synth.sequences=6 \
    --out runs/corpus3
  # Two data-parallel processes of one thread each (configs/multiroom.yaml says why).
  tools/launch_local.sh 2 "$rpr" train --config "$config" --out runs/multiroom
  "$rpr" export --checkpoint runs/multiroom/checkpoints/best.pt --out runs/multiroom/model.pt
  checkpoint=runs/multiroom/model.pt
fi

heldout_rooms=${RPR_HELDOUT_ROOMS:-3}
if ! [[ "$heldout_rooms" =~ ^[1-9][0-9]*$ ]]; then
  echo "multiroom.sh: RPR_HELDOUT_ROOMS must be a positive integer, got '$heldout_rooms'" >&2
  exit 2
fi
heldout=runs/heldout
if [ "$heldout_rooms" != 3 ]; then heldout=runs/heldout_$heldout_rooms; fi
"$rpr" synth --config configs/synth.yaml --rooms "$heldout_rooms" --set seed=9001 \
  --set synth.sequences=12 --out "$heldout" --quiet
rooms=()
for seed in $(seq 9001 $((9000 + heldout_rooms))); do rooms+=("$heldout/room_$seed"); done
for seed in 1 2 3; do
  room=runs/heldout_default/synth_s$seed
  [ -f "$room/synth.yaml" ] ||
    "$rpr" synth --config configs/synth.yaml --set seed=$seed --set synth.sequences=20 \
      --out "$room" --quiet
  rooms+=("$room")
done

table=$(mktemp)
trap 'rm -f "$table"' EXIT
for room in "${rooms[@]}"; do
  name=$(basename "$room")
  out=$eval_out/$name
  "$rpr" eval --config "$config" --checkpoint "$checkpoint" --set dataset.format=7scenes \
    --set dataset.root="$room" --set threads=0 "${extra[@]}" --out "$out" --no-plots --quiet \
    >/dev/null
  /usr/bin/python3 - "$out/metrics.json" "$name" >>"$table" <<'EOF'
import json, sys
rows = json.load(open(sys.argv[1]))["rows"]
cells = []
for row in rows:
    if row["threshold"] < 0.3 - 1e-9:
        continue
    m = row["model"]
    if row["pairs"] == 0 or m.get("mase_t_l1") is None:
        cells.append("n/a")
    else:
        cells.append(f'{m["mase_t_l1"]:.2f} / {m["mase_r_l1"]:.2f}')
print(f"| {sys.argv[2]} | " + " | ".join(cells) + " |")
EOF
done
echo "## $checkpoint ($config) on held-out rooms: MASE t / R (L1) per overlap threshold (naive = 1)"
echo
echo "| room | >= 0.3 | >= 0.4 | >= 0.5 | >= 0.6 | >= 0.7 | >= 0.8 | >= 0.9 |"
echo "|---|---|---|---|---|---|---|---|"
cat "$table"
