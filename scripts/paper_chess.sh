#!/usr/bin/env bash
# The paper's chess experiment (Shalev et al., ECCV Workshops 2020; issue 30 item 5) on a
# rendering of the real chess camera paths: renders a room around the pseudo-ground-truth chess
# poses (rpr synth --trajectory, every STEP-th frame), trains on pairs with overlap >= 0.6 (as the
# paper), evaluates across the thresholds 0.1 .. 0.9 and per overlap range, and writes the table
# and figures of docs/paper_chess.md into OUT:
#   OUT/table.md, OUT/ranges.csv, OUT/stability.csv, OUT/accuracy_vs_range.png,
#   OUT/stability_t.png, OUT/stability_r.png
# usage: scripts/paper_chess.sh [OUT]   (default runs/paper_chess; RPR=build/tools/rpr, STEP=8)
# About 6 minutes on 2 cores shared with other builds (render 32 s, training 198 s on one torch
# thread, evaluation ~2 min).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/paper_chess}"
rpr="${RPR:-build/tools/rpr}"
step="${STEP:-8}"
python="${PYTHON:-/usr/bin/python3}"
config=configs/paper_chess.yaml
poses=data/real_poses/7scenes/chess/pgt_dslam/chess_train.txt  # and chess_test.txt beside it
scene="$out/scene"
mkdir -p "$out"
set_root=(--set "dataset.root=$scene")

if [ ! -f "$scene/synth.yaml" ]; then
  "$rpr" synth --config "$config" --trajectory "$poses" --trajectory-step "$step" --out "$scene" -q
fi
if [ ! -f "$out/train/checkpoints/last.pt" ]; then
  "$rpr" train --config "$config" "${set_root[@]}" --out "$out/train" --force -q
fi
checkpoint="$out/train/checkpoints/last.pt"

# Metric stability: the sweep over the thresholds 0.1 .. 0.9 (overlap >= tau).
"$rpr" eval --config "$config" "${set_root[@]}" --checkpoint "$checkpoint" --out "$out/sweep" \
  --no-plots -q > /dev/null

# Accuracy per overlap range: the test x train pairs, filtered into ranges, each evaluated alone.
"$rpr" pairs --config "$config" "${set_root[@]}" --anchor-split train --query-split test \
  --out "$out/pairs" -q > /dev/null
mkdir -p "$out/ranges"
ranges=("0.1 0.3" "0.3 0.5" "0.5 0.7" "0.7 0.9" "0.9 1.0")
for range in "${ranges[@]}"; do
  read -r lo hi <<< "$range"
  name="range_${lo}_${hi}"
  top="$hi"
  [ "$hi" != "1.0" ] && top=$("$python" -c "print($hi - 1e-6)")
  "$rpr" pairs filter "$out/pairs/pairs_train_test.npy" --min "$lo" --max "$top" \
    -o "$out/ranges/$name.npy" > /dev/null
  "$rpr" eval --config "$config" "${set_root[@]}" --checkpoint "$checkpoint" \
    --set "eval.pairs=$out/ranges/$name.npy" --set "eval.thresholds=[$lo]" \
    --out "$out/$name" --no-plots -q > /dev/null
done

"$python" - "$out" "${ranges[@]}" <<'EOF'
import csv, sys
out, ranges = sys.argv[1], [r.split() for r in sys.argv[2:]]

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))

def num(text):
    return float(text) if text not in ("", "nan", "NaN") else float("nan")

# Per range: model and naive, median errors and MASE.
keys = ["pairs", "subspace_diameter", "median_t", "median_r", "mase_t_l1", "mase_r_l1"]
with open(f"{out}/ranges.csv", "w") as f:
    f.write("range,model," + ",".join(keys) + "\n")
    range_rows = []
    for lo, hi in ranges:
        for row in rows(f"{out}/range_{lo}_{hi}/metrics.csv"):
            f.write(f"{lo}-{hi},{row['model']}," + ",".join(row[k] for k in keys) + "\n")
            range_rows.append((f"{lo}-{hi}", row))
# Stability: MAPE, MASE, MAPSE (L1, L2) of the model across the thresholds.
metrics = [f"{m}_{q}_{p}" for q in ("t", "r") for m in ("mape", "mase", "mapse") for p in ("l1", "l2")]
sweep = rows(f"{out}/sweep/metrics.csv")
with open(f"{out}/stability.csv", "w") as f:
    f.write("threshold,model,pairs,subspace_diameter,median_t,median_r," + ",".join(metrics) + "\n")
    for row in sweep:
        f.write(",".join(row[k] for k in ["threshold", "model", "pairs", "subspace_diameter",
                                          "median_t", "median_r"] + metrics) + "\n")

def fmt(x, digits=3):
    v = num(x)
    return "-" if v != v else f"{v:.{digits}f}"

md = ["## Accuracy per overlap range (test x train pairs in the range; model / naive)", "",
      "| overlap range | pairs | subspace diameter (m) | median e_t (m) | median e_R (deg) | MASE t | MASE R |",
      "|---|---|---|---|---|---|---|"]
by_range = {}
for name, row in range_rows:
    by_range.setdefault(name, {})[row["model"]] = row
for name, pair in by_range.items():
    m, n = pair["model"], pair["naive"]
    md.append(f"| {name} | {m['pairs']} | {fmt(m['subspace_diameter'], 2)} | "
              f"{fmt(m['median_t'])} / {fmt(n['median_t'])} | {fmt(m['median_r'], 1)} / "
              f"{fmt(n['median_r'], 1)} | {fmt(m['mase_t_l1'], 2)} | {fmt(m['mase_r_l1'], 2)} |")
md += ["", "## Metric stability across thresholds (pairs with overlap >= tau; the model)", "",
       "| tau | pairs | diameter (m) | median e_t (m) | " +
       " | ".join(k.replace("_", " ") for k in metrics) + " |",
       "|" + "---|" * (4 + len(metrics))]
for row in sweep:
    if row["model"] != "model":
        continue
    md.append(f"| {row['threshold']} | {row['pairs']} | {fmt(row['subspace_diameter'], 2)} | "
              f"{fmt(row['median_t'])} | " + " | ".join(fmt(row[k], 2) for k in metrics) + " |")
open(f"{out}/table.md", "w").write("\n".join(md) + "\n")
print("\n".join(md))
EOF

# Figures (gnuplot): accuracy vs overlap range; MAPE, MASE, MAPSE (L1, L2) vs threshold.
if command -v gnuplot > /dev/null; then
  gnuplot <<EOF
set datafile separator ","
set terminal pngcairo size 900,420 font ",10"
set key outside right
set grid
set output "$out/accuracy_vs_range.png"
set multiplot layout 1,2 title "chess (rendered around the real camera paths): accuracy per overlap range"
set xlabel "overlap range"
set ylabel "median e_t (m)"
set style data linespoints
plot "< grep '^[0-9].*,model,' $out/ranges.csv" using 0:5:xtic(1) title "model" lw 2, \
     "< grep '^[0-9].*,naive,' $out/ranges.csv" using 0:5:xtic(1) title "naive" lw 2 dt 2
set ylabel "median e_R (deg)"
plot "< grep '^[0-9].*,model,' $out/ranges.csv" using 0:6:xtic(1) title "model" lw 2, \
     "< grep '^[0-9].*,naive,' $out/ranges.csv" using 0:6:xtic(1) title "naive" lw 2 dt 2
unset multiplot
set xlabel "overlap threshold tau (pairs with overlap >= tau)"
set ylabel "metric value"
set output "$out/stability_t.png"
set title "translation: MAPE, MASE, MAPSE (L1, L2) of the model"
names = "MAPE_L1 MAPE_L2 MASE_L1 MASE_L2 MAPSE_L1 MAPSE_L2"
plot for [c=7:12] "< grep '^[0-9].*,model,' $out/stability.csv" using 1:c title word(names, c - 6) lw 2
set output "$out/stability_r.png"
set title "rotation: MAPE, MASE, MAPSE (L1, L2) of the model"
plot for [c=13:18] "< grep '^[0-9].*,model,' $out/stability.csv" using 1:c title word(names, c - 12) lw 2
EOF
fi
echo "written: $out/table.md, $out/ranges.csv, $out/stability.csv and the figures"
