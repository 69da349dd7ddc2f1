#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages, builds (Release, and the
# sanitizer build of the torch-free rooms: clang, ASan + UBSan), and runs the whole test suite
# in both. Prints each phase's wall time at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${RPR_JOBS:-$(nproc)}"
phases=()
phase() {  # phase NAME COMMAND...
  local name="$1" start=$SECONDS
  shift
  "$@"
  phases+=("$(printf '%-28s %5d s' "$name" $((SECONDS - start)))")
}
phase "install (apt)" bash scripts/install_deps.sh
phase "build (Release)" bash scripts/build.sh release
phase "build (sanitizers)" bash scripts/build.sh sanitize
echo "== tests (Release) =="
phase "tests (Release)" ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests (ASan + UBSan, torch-free rooms) =="
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  phase "tests (ASan + UBSan)" ctest --test-dir build-asan --output-on-failure -j "$jobs"
echo "== test.sh phase times =="
printf '  %s\n' "${phases[@]}"
