#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages, builds (Release, and the
# ASan+UBSan build of the torch-free layers), and runs the whole test suite in both.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh release
bash scripts/build.sh sanitize
jobs="${RPR_JOBS:-$(nproc)}"
echo "== tests (Release) =="
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests (ASan + UBSan, torch-free layers) =="
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"
