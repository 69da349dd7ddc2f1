#!/usr/bin/env bash
# Builds the libFuzzer harnesses of every parser (fuzz/, clang, ASan + UBSan) and runs each one
# for SECONDS (default 60), one after the other, from seed corpora built out of the real poses
# (data/real_poses) and small fixtures (fuzz/seeds/). Prints one row per target: executions,
# coverage (libFuzzer's final cov: and ft:), corpus size, crashes. Exits non-zero when a target
# crashed, timed out or ran out of memory; the reproducer's path is in the output (crash-*,
# timeout-*, oom-*, leak-* under <build dir>/crashes/<target>/).
#
# usage: scripts/fuzz.sh [SECONDS] [TARGET ...]     (targets: without _fuzzer; default: all)
#   RPR_FUZZ_TORCH=1  also build and run the checkpoint harness in build-fuzz-torch/ (libtorch,
#                     clang against Debian's gcc-built libtorch; several minutes to compile)
#   RPR_JOBS=N        compile jobs (default 2)
#   RPR_FUZZ_BUILD_DIR=DIR  build directory (default build-asan: the sanitizer build of
#                     scripts/build.sh sanitize, which also runs the torch-free test suite
#                     under ASan + UBSan; the torch build is build-fuzz-torch)
# Installs nothing (scripts/install_deps.sh installs clang and its fuzzer runtime).
set -euo pipefail
cd "$(dirname "$0")/.."
top="$(pwd)"
seconds="${1:-60}"
shift || true
jobs="${RPR_JOBS:-2}"
dir="${RPR_FUZZ_BUILD_DIR:-build-asan}"
torch_dir=build-fuzz-torch
lock=/tmp/rpr-build.lock

all_targets=(seven_scenes_pose seven_scenes_split intrinsics cambridge pose_list npy pair_file
             pose_file config config_set image)
torch_targets=(checkpoint)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=("${all_targets[@]}")
  if [ "${RPR_FUZZ_TORCH:-0}" = 1 ]; then targets+=("${torch_targets[@]}"); fi
fi

for tool in clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (run scripts/install_deps.sh)" >&2; exit 2; }
done

launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O1 with line tables: fast enough to fuzz, readable sanitizer stacks; asserts stay on.
common=(-G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -fno-omit-frame-pointer"
        -DRPR_FUZZ=ON -DRPR_BUILD_TESTS=OFF -DRPR_BUILD_BENCH=OFF "${launcher[@]}")

build() {  # build DIR TORCH TARGET...
  local build_dir="$1" with_torch="$2"
  shift 2
  if [ ! -f "$build_dir/build.ninja" ]; then
    if [ "$build_dir" = build-asan ]; then  # the shared sanitizer build, configured in one place
      flock "$lock" bash scripts/build.sh sanitize
    else
      cmake -S . -B "$build_dir" "${common[@]}" -DRPR_WITH_TORCH="$with_torch" >/dev/null
    fi
  fi
  local names=(make_seeds)
  for t in "$@"; do names+=("${t}_fuzzer"); done
  echo "== fuzz.sh: building ${names[*]} in $build_dir/ =="
  flock "$lock" cmake --build "$build_dir" -j "$jobs" --target "${names[@]}"
}

plain=()
torch=()
for t in "${targets[@]}"; do
  if [[ " ${torch_targets[*]} " == *" $t "* ]]; then torch+=("$t"); else plain+=("$t"); fi
  [ -f "fuzz/${t}_fuzzer.cpp" ] || { echo "fuzz.sh: no target '$t' (fuzz/${t}_fuzzer.cpp)" >&2; exit 2; }
done
start=$(date +%s)
build "$dir" OFF "${plain[@]}"
if [ ${#torch[@]} -gt 0 ]; then build "$torch_dir" ON "${torch[@]}"; fi
echo "== fuzz.sh: build took $(( $(date +%s) - start )) s =="

# ---- Seed corpora: a few real files per format (heads of the larger ones) and fixtures ----
poses=data/real_poses  # the repository's copy of ../shared/data/real_poses (same bytes)
corpus="$dir/corpus"
# The harnesses write each input to a file of their own temp dir: on tmpfs, because ext4 flushes
# a truncated-and-rewritten file on close (auto_da_alloc), ~100x slower than the parse itself.
tmp_base=/dev/shm
[ -d "$tmp_base" ] && [ -w "$tmp_base" ] || tmp_base="$top/$dir"
TMPDIR="$(mktemp -d "$tmp_base/rpr-fuzz-run.XXXXXX")"
export TMPDIR
trap 'rm -rf "$TMPDIR"' EXIT
# Pair files, images (and checkpoints in the torch build) from rpr's own writers.
"$dir/fuzz/make_seeds" "$corpus"
if [ ${#torch[@]} -gt 0 ]; then "$torch_dir/fuzz/make_seeds" "$corpus"; fi
seeds() {  # seeds TARGET: (re)creates $corpus/TARGET from the real poses and fuzz/seeds/TARGET
  local t="$1" out="$corpus/$1"
  mkdir -p "$out"
  if [ -d "fuzz/seeds/$t" ]; then cp -f fuzz/seeds/"$t"/* "$out"/; fi
  case "$t" in
    seven_scenes_pose)
      for f in $(ls "$poses"/7scenes/heads/native/seq-01/*.pose.txt | head -4); do
        cp -f "$f" "$out/$(basename "$f")"
      done ;;
    config)
      for f in quick synth_small chess cambridge_KingsCollege; do cp -f "configs/$f.yaml" "$out/"; done ;;
    seven_scenes_split)
      cp -f "$poses"/7scenes/heads/native/TrainSplit.txt "$out/TrainSplit.txt"
      printf 'sequence1\nsequence2\n' >"$out/two_sequences.txt" ;;
    cambridge)
      for scene in KingsCollege ShopFacade GreatCourt; do
        head -n 12 "$poses/cambridge/$scene/dataset_train.txt" >"$out/$scene.txt"
      done ;;
    pose_list)
      head -n 8 "$poses"/7scenes/heads/pgt_sfm/heads_train.txt >"$out/heads_sfm.txt"
      head -n 8 "$poses"/7scenes/chess/pgt_dslam/chess_test.txt >"$out/chess_dslam.txt" ;;
    pose_file)
      head -n 8 "$poses"/7scenes/heads/pgt_sfm/heads_test.txt >"$out/absolute_heads.txt"
      # Relative lines "anchor query qw qx qy qz tx ty tz [confidence]" from pairs of real rows.
      paste -d' ' <(head -n 6 "$poses"/7scenes/fire/pgt_sfm/fire_train.txt | cut -d' ' -f1) \
        <(head -n 6 "$poses"/7scenes/fire/pgt_sfm/fire_test.txt) | cut -d' ' -f1-9 \
        >"$out/relative_fire.txt"
      if command -v zip >/dev/null 2>&1; then
        local zdir="$TMPDIR/zip-seed"
        mkdir -p "$zdir"
        head -n 5 "$poses"/7scenes/heads/pgt_sfm/heads_test.txt | cut -d' ' -f1-8 >"$zdir/pose_heads.txt"
        rm -f "$out/mapfree.zip"
        (cd "$zdir" && zip -q -X "$top/$out/mapfree.zip" pose_heads.txt)
      fi ;;
  esac
  [ -n "$(ls -A "$out")" ] || echo "x" >"$out/empty_seed"
}

table=()
failed=0
for t in "${targets[@]}"; do
  bin="$dir/fuzz/${t}_fuzzer"
  leaks=1
  if [[ " ${torch_targets[*]} " == *" $t "* ]]; then
    bin="$torch_dir/fuzz/${t}_fuzzer"
    # libtorch 1.13's zip reader leaks ~900 bytes when it refuses an archive (inside
    # libtorch_cpu.so, not ours): LeakSanitizer off for this target, ASan and UBSan stay on.
    leaks=0
  fi
  seeds "$t"
  crashes="$dir/crashes/$t"
  mkdir -p "$crashes"
  log="$dir/logs/$t.log"
  mkdir -p "$(dirname "$log")"
  echo "== fuzz.sh: $t for ${seconds} s =="
  set +e
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" \
    UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -detect_leaks="$leaks" -artifact_prefix="$crashes/" "$corpus/$t" \
      >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -oE '^stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || true)
  last=$(grep -E '#[0-9]+.*(cov|ft):' "$log" | tail -n 1 || true)
  cov=$(grep -oE 'cov: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || true)
  ft=$(grep -oE 'ft: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || true)
  files=$(find "$corpus/$t" -type f | wc -l)
  found=$(grep -oE "Test unit written to [^ ]+" "$log" | sed 's/Test unit written to //' || true)
  n_found=$(grep -c . <<<"$found" || true)
  if [ "$rc" -ne 0 ] || [ "$n_found" -gt 0 ]; then
    failed=1
    echo "fuzz.sh: $t FAILED (exit $rc); log $log" >&2
    grep -E "ERROR: |SUMMARY: |runtime error|terminate called|what\(\)" "$log" | head -n 8 >&2 || true
    for f in $found; do echo "fuzz.sh: reproducer $f (run: $bin $f)" >&2; done
  fi
  table+=("$(printf '| %-18s | %10s | %6s | %6s | %6s | %7s |' "$t" "${execs:-?}" "${cov:-?}" \
    "${ft:-?}" "$files" "$n_found")")
done

echo
echo "fuzz.sh: ${seconds} s per target ($(( $(date +%s) - start )) s in all with the build)"
echo "| target             | executions |    cov |     ft | corpus | crashes |"
echo "|--------------------|------------|--------|--------|--------|---------|"
printf '%s\n' "${table[@]}"
exit "$failed"
