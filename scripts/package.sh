#!/usr/bin/env bash
# Installs rpr like a C++ tool and checks the result (issue 28, item 6), on an existing Release
# build (scripts/build.sh):
#   1. cmake --install into a temporary prefix P; P/bin/rpr --help, eval --help, and the shipped
#      model's config found by its documented relative path, all from another directory;
#   2. cpack -G DEB; the .deb installed with dpkg -i (as root, or with sudo), /usr/bin/rpr --help
#      from another directory, then removed again (dpkg -r), unless RPR_KEEP_DEB=1.
# usage: scripts/package.sh [BUILD_DIR]   (default build/)   Leaves the .deb in BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
build="$(cd "${1:-build}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== cmake --install into a temporary prefix =="
cmake --install "$build" --prefix "$work/prefix" >/dev/null
for f in bin/rpr share/rpr/configs/quick.yaml share/rpr/models/synth_multiroom.pt \
         share/rpr/models/synth_multiroom.yaml share/doc/rpr/LICENSE; do
  [ -e "$work/prefix/$f" ] || { echo "package: $f missing from the install tree" >&2; exit 1; }
done
mkdir "$work/elsewhere"
(
  cd "$work/elsewhere"
  "$work/prefix/bin/rpr" --help >/dev/null
  "$work/prefix/bin/rpr" eval --help >/dev/null
  # The shipped configs and model are found by their documented relative paths from any
  # directory: a small synthetic scene from a shipped config, the shipped model exported.
  RPR_SHARE_DIR= "$work/prefix/bin/rpr" synth --config configs/synth_small.yaml \
    --set synth.frames_per_sequence=3 --out "$work/scene" --quiet
  RPR_SHARE_DIR= "$work/prefix/bin/rpr" export --checkpoint models/synth_multiroom.pt \
    --out "$work/model.pt" --quiet
)
[ -f "$work/scene/TrainSplit.txt" ] && [ -f "$work/model.pt" ] ||
  { echo "package: the shipped config or model was not found from another directory" >&2; exit 1; }
echo "installed tree: bin/rpr, share/rpr/{configs,models}, share/doc/rpr: ok"

echo "== cpack -G DEB =="
(cd "$build" && cpack -G DEB >/dev/null)
deb="$(ls -t "$build"/rpr_*.deb | head -1)"
echo "built $deb ($(du -h "$deb" | cut -f1))"
dpkg-deb --info "$deb" | grep -E '^ (Package|Version|Depends):' | cut -c1-160
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO dpkg -i "$deb" >/dev/null
(cd "$work/elsewhere" && /usr/bin/rpr --help >/dev/null && /usr/bin/rpr eval --help >/dev/null)
echo "dpkg -i $(basename "$deb"), /usr/bin/rpr --help: ok"
if [ "${RPR_KEEP_DEB:-0}" != 1 ]; then $SUDO dpkg -r rpr >/dev/null; fi
