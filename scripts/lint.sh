#!/usr/bin/env bash
# Lint: clang-format (.clang-format: Google base, 100 columns) on every C++ file of the tree, and
# clang-tidy (.clang-tidy: bugprone, performance) on the C++ files changed since BASE.
# usage: scripts/lint.sh [BASE]   (BASE: a git revision, default HEAD~1; needs build/ configured
#                                   by scripts/build.sh; clang-tidy's compile database is
#                                   configured afresh without unity files, RPR_UNITY=OFF)
# Exits 1 when a file is not formatted or clang-tidy reports a warning in our files.
set -euo pipefail
cd "$(dirname "$0")/.."
base="${1:-HEAD~1}"
status=0

mapfile -t all < <(git ls-files '*.cpp' '*.h')
if ! clang-format --dry-run --Werror "${all[@]}" 2>/tmp/rpr_lint_format.$$; then
  echo "lint: files not formatted (run: clang-format -i FILE):"
  grep -oE '^[^: ]+\.(cpp|h):[0-9]+:[0-9]+: (warning|error)' /tmp/rpr_lint_format.$$ |
    cut -d: -f1 | sort -u | sed 's/^/  /'
  status=1
else
  echo "lint: clang-format: ${#all[@]} files formatted"
fi
rm -f /tmp/rpr_lint_format.$$

if ! git rev-parse --verify -q "$base" >/dev/null; then
  echo "lint: no revision $base; clang-tidy skipped"
  exit $status
fi
mapfile -t changed < <(git diff --name-only --diff-filter=AM "$base" -- '*.cpp' | sort -u)
if [ ${#changed[@]} -eq 0 ]; then
  echo "lint: clang-tidy: no C++ sources changed since $base"
  exit $status
fi
if [ ! -f build/compile_commands.json ]; then
  echo "lint: build/compile_commands.json missing (run scripts/build.sh first)" >&2
  exit 2
fi
# The build compiles some rooms as unity files (RPR_UNITY), whose sources are not in its compile
# database: clang-tidy gets one of its own, configured without them (no compile).
db=$(mktemp -d)
cmake -S . -B "$db/build" -G Ninja -DRPR_UNITY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  "-DCMAKE_CXX_COMPILER=$(grep -m1 '^CMAKE_CXX_COMPILER:' build/CMakeCache.txt | cut -d= -f2)" \
  >/dev/null
# Only the sources this build compiles (the torch-free and the torch layers alike).
tidy=()
for f in "${changed[@]}"; do
  if grep -q "\"file\": \"$(pwd)/$f\"" "$db/build/compile_commands.json"; then tidy+=("$f"); fi
done
echo "lint: clang-tidy on ${#tidy[@]} changed sources (since $base)"
jobs="${RPR_JOBS:-$(nproc)}"
log=$(mktemp)
# GCC's precompiled headers mean nothing to clang: the compile commands without them.
sed -E 's/ -include [^ ]*cmake_pch\.hxx//g; s/ -Winvalid-pch//g' "$db/build/compile_commands.json" \
  > "$db/compile_commands.json"
printf '%s\n' "${tidy[@]}" | xargs -r -P "$jobs" -n 1 clang-tidy -p "$db" --quiet \
  --extra-arg=-Wno-unknown-warning-option 2>/dev/null >"$log" || true
if grep -qE "^$(pwd)/(src|tests|tools|bench)/[^:]+:[0-9]+:[0-9]+: (warning|error):" "$log"; then
  grep -E -A3 "^$(pwd)/(src|tests|tools|bench)/[^:]+:[0-9]+:[0-9]+: (warning|error):" "$log"
  echo "lint: clang-tidy found problems (above)"
  status=1
else
  echo "lint: clang-tidy: clean"
fi
rm -rf "$log" "$db"
exit $status
