#!/usr/bin/env bash
# Where build and test time goes: reads a build directory's .ninja_log (written by any build) and
# prints, per target, the compile time (sum over its objects, and their count) and the link or
# archive time, largest first, then the total; with --ctest, also runs the suite and prints each
# CTest test's time. Times are wall-clock per job (ninja runs -j jobs at once), so the sums are
# CPU-ish seconds, comparable between two builds made with the same -j on one machine.
# usage: scripts/build_times.sh [BUILD_DIR] [--ctest]    (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build}"
log="$dir/.ninja_log"
[ -f "$log" ] || { echo "build_times: $log not found (build first: scripts/build.sh)" >&2; exit 2; }
/usr/bin/python3 - "$log" <<'PY'
import collections, re, sys
latest = {}
for line in open(sys.argv[1]):
    if line.startswith('#'):
        continue
    start, end, _, output, _ = line.rstrip('\n').split('\t')
    latest[output] = (int(end) - int(start)) / 1000.0   # the last build of each output
compile_s = collections.Counter()
objects = collections.Counter()
link_s = {}
for output, seconds in latest.items():
    m = re.search(r'CMakeFiles/([^/]+)\.dir/', output)
    if m and (output.endswith('.o') or output.endswith('.gch')):
        compile_s[m.group(1)] += seconds
        objects[m.group(1)] += 1
    else:
        link_s[output.split('/')[-1]] = seconds
targets = sorted(set(compile_s) | set(link_s), key=lambda t: -(compile_s[t] + link_s.get(t, 0) +
                 link_s.get('lib%s.a' % t, 0)))
print('| target | compile s (objects) | link / archive s |')
print('|---|---:|---:|')
for t in targets:
    link = link_s.get(t, link_s.get('lib%s.a' % t))
    if t.startswith('lib') and t.endswith('.a') and t[3:-2] in compile_s:
        continue
    if t not in compile_s and link is None:
        continue
    print('| %s | %.1f (%d) | %s |' % (t, compile_s[t], objects[t],
                                       '' if link is None else '%.1f' % link))
print('| **total** | **%.1f** (%d) | **%.1f** |' % (sum(compile_s.values()),
      sum(objects.values()), sum(link_s.values())))
PY
if [ "${2:-}" = --ctest ]; then
  echo
  echo '| CTest test | s |'
  echo '|---|---:|'
  ctest --test-dir "$dir" -j "${RPR_JOBS:-$(nproc)}" 2>&1 |
    sed -nE 's/.*Test +#[0-9]+: ([^ ]+) \.+ +Passed +([0-9.]+) sec/| \1 | \2 |/p' | sort -t'|' -k3 -rn
fi
