#!/usr/bin/env bash
# Configures and builds rpr. usage: scripts/build.sh [release|debug|sanitize] (default release)
#   release  -> build/          (Release, all layers, tests, benchmarks)
#   debug    -> build-debug/    (Debug, all layers)
#   sanitize -> build-asan/     (clang, -O1, ASan + UBSan + fuzzer coverage, the torch-free rooms,
#                                their tests and the fuzz harnesses)
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-release}"
jobs="${RPR_JOBS:-$(nproc)}"
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
case "$kind" in
  release) dir=build; flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  debug) dir=build-debug; flags=(-DCMAKE_BUILD_TYPE=Debug) ;;
  # The torch-free rooms with clang, ASan + UBSan and libFuzzer's coverage instrumentation, at
  # -O1 with line tables: one build serves the sanitizer test suite and the fuzzers
  # (scripts/fuzz.sh builds its harnesses here).
  sanitize) dir=build-asan
            flags=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
                   "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -fno-omit-frame-pointer"
                   -DRPR_FUZZ=ON -DRPR_WITH_TORCH=OFF -DRPR_BUILD_BENCH=OFF) ;;
  *) echo "usage: $0 [release|debug|sanitize]" >&2; exit 2 ;;
esac
cmake -S . -B "$dir" -G Ninja "${flags[@]}" "${launcher[@]}" >/dev/null
# The compiler's output goes to the terminal and to $dir/build.log; a warning in our own files
# fails the build (scripts/check_warnings.sh). ccache replays the warnings of cached compiles.
cmake --build "$dir" -j "$jobs" 2>&1 | tee "$dir/build.log"
bash scripts/check_warnings.sh "$dir/build.log"
echo "built $kind in $dir/"
if [ -x "$dir/tools/rpr" ]; then
  echo "the rpr binary: $(pwd)/$dir/tools/rpr  (put it on PATH: export PATH=\"$(pwd)/$dir/tools:\$PATH\")"
fi
