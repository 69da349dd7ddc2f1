#!/usr/bin/env bash
# Benchmark of rpr score on the real chess poses (no images needed): a relative file of up to
# 1M ground-truth test x train pairs and an absolute file of 100k queries (the 2000 test poses
# and 98k jittered copies of them, as a test split of a pose list), with wall time and peak
# memory (GNU time) and the phases rpr score logs (read, naive fit, pairs, join, score, write;
# absolute: read, best map overlap, score, write).
# usage: scripts/bench_score.sh [RELATIVE_PAIRS] [ABSOLUTE_QUERIES]
#   RPR=PATH            the rpr binary (default build/tools/rpr), e.g. an older build to compare
#   RPR_BENCH_OUT=DIR   keep each run's output directory as DIR/relative and DIR/absolute
set -euo pipefail
cd "$(dirname "$0")/.."
pairs="${1:-1000000}"
queries="${2:-100000}"
rpr="${RPR:-build/tools/rpr}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
root="$PWD/data/real_poses/7scenes/chess/pgt_dslam"
cat > "$work/chess.yaml" <<YAML
dataset: {format: pose_list, root: $root, name: chess, train_file: chess_train.txt,
          test_file: chess_test.txt}
YAML
"$rpr" pairs --config "$work/chess.yaml" --query-split test --set pairs.min_score=0.1 \
  --out "$work/pairs" --quiet
/usr/bin/python3 - "$work" "$pairs" "$queries" "$root" <<'PY'
import json, sys
import numpy as np
work, n_pairs, n_queries, root = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
p = np.load(f"{work}/pairs/pairs_train_test.npy")
side = json.load(open(f"{work}/pairs/pairs_train_test.json"))
a_names, q_names = side["anchor_frames"], side["query_frames"]
rng = np.random.default_rng(0)
p = p[rng.permutation(len(p))[: min(n_pairs, len(p))]]
with open(f"{work}/relative.txt", "w") as f:
    for r in p:
        f.write(f"{a_names[r['anchor']]} {q_names[r['query']]} {r['qw']:.9g} {r['qx']:.9g} "
                f"{r['qy']:.9g} {r['qz']:.9g} {r['tx'] + 0.05:.9g} {r['ty']:.9g} {r['tz']:.9g}\n")
print(f"relative pairs: {len(p)}")
# Absolute: the test poses and jittered copies (a pose list test split of n_queries frames).
lines = [l.split() for l in open(f"{root}/chess_test.txt") if l.strip()]
with open(f"{work}/big_test.txt", "w") as t, open(f"{work}/absolute.txt", "w") as a:
    for i in range(n_queries):
        name, *v = lines[i % len(lines)]
        v = np.array(v[:7], dtype=float)
        if i >= len(lines):
            v[4:7] += rng.normal(0, 0.05, 3)
            name = name.replace(".color.png", f"-jitter{i}.color.png")
        t.write(f"{name} " + " ".join(f"{x:.9g}" for x in v) + "\n")
        v[4:7] += 0.02
        a.write(f"{name} " + " ".join(f"{x:.9g}" for x in v) + "\n")
print(f"absolute queries: {n_queries}")
PY
ln -s "$root/chess_train.txt" "$work/chess_train.txt"
cat > "$work/big.yaml" <<YAML
dataset: {format: pose_list, root: $work, image_root: $root, name: chess,
          train_file: chess_train.txt, test_file: big_test.txt}
YAML
echo
echo "| input | entries | wall s | peak RSS MiB | phases (rpr score's own log) |"
echo "|---|---:|---:|---:|---|"
for kind in relative absolute; do
  config="$work/chess.yaml"
  [ "$kind" = absolute ] && config="$work/big.yaml"
  /usr/bin/time -f "%e %M" -o "$work/time_$kind" "$rpr" score --config "$config" \
    --no-plots --predictions "$work/$kind.txt" --out "$work/out_$kind" >/dev/null \
    2>"$work/err_$kind" || { echo "rpr score ($kind) failed:"; tail -3 "$work/err_$kind"; exit 1; }
  read -r seconds kib < "$work/time_$kind"
  entries=$(grep -vc '^#' "$work/$kind.txt")
  phases=$(grep -o 'phases: .*' "$work/err_$kind" | sed 's/^phases: //')
  echo "| $kind | $entries | $seconds | $((kib / 1024)) | $phases |"
  if [ -n "${RPR_BENCH_OUT:-}" ]; then
    mkdir -p "$RPR_BENCH_OUT"
    rm -rf "${RPR_BENCH_OUT:?}/$kind"
    cp -r "$work/out_$kind" "$RPR_BENCH_OUT/$kind"
  fi
done
