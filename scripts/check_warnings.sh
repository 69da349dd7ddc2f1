#!/usr/bin/env bash
# Fails when a build log holds a compiler warning located in our own files (src/, tests/,
# tools/, bench/). Warnings located in third-party or system headers are counted, not fatal.
# usage: scripts/check_warnings.sh BUILD_LOG
set -euo pipefail
log="$1"
top="$(cd "$(dirname "$0")/.." && pwd)"
# Paths as the compiler prints them: absolute, from the top, or from the build directory ("../").
ours=$(grep -E "^(${top}/|\.\./)?(src|tests|tools|bench)/[^:]+:[0-9]+:[0-9]+: warning:" "$log" |
  sort -u || true)
others=$(grep -cE ": warning:" "$log" || true)
if [ -n "$ours" ]; then
  echo "check_warnings: compiler warnings in our files (fix them; the build must stay warning-free):" >&2
  echo "$ours" >&2
  exit 1
fi
echo "check_warnings: no warnings in our files (${others} warning lines in all, from other headers)"
