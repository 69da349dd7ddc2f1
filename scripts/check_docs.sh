#!/usr/bin/env bash
# The docs check (issue 28): every `rpr ...` command line in README.md and docs/*.md names a real
# subcommand and only flags its --help lists, every relative link and #anchor resolves, and every
# config key named in backticks is declared (`rpr keys`). Prints FILE:LINE: problem, exits 1 on any.
# usage: scripts/check_docs.sh [ROOT]      check ROOT (default: this checkout) after the build
#        scripts/check_docs.sh --self-test check the checker: a fixture with a broken command,
#                                          flag, link, anchor and key must be rejected (each named)
#   RPR=PATH: the rpr binary (default build/tools/rpr of this checkout)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rpr="${RPR:-$here/build/tools/rpr}"
py=/usr/bin/python3
if [ ! -x "$rpr" ]; then
  echo "check_docs: $rpr not found; build first (scripts/build.sh release) or set RPR" >&2
  exit 2
fi

if [ "${1:-}" != "--self-test" ]; then
  exec "$py" "$here/scripts/check_docs.py" --root "${1:-$here}" --rpr "$rpr"
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/good/docs" "$tmp/bad/docs"
# A fixture that must pass: commands, flags, --set keys, links, anchors and keys that exist.
cat > "$tmp/good/README.md" <<'EOF'
# Guide

See [the page](docs/page.md#a-heading-with-code-and-punctuation) and [below](#usage).

## Usage

```sh
rpr train --config configs/quick.yaml --set train.lr=3e-4 --out runs/q \
  --set loader.batch_size=16
RPR_X=1 rpr pairs stats a.npy --out s --thresholds 0.1,0.5
tools/launch_local.sh 2 build/tools/rpr train --resume runs/q
```

Inline: `rpr eval --checkpoint x.pt`, the key `train.lr`, `loader.rotate_deg: 20`,
`dataset.camera.{fx,fy}`, `generalize.checkpoints.*`, a file `configs/quick.yaml`.
EOF
cat > "$tmp/good/docs/page.md" <<'EOF'
# Page

## A heading, with `code` and punctuation!

Back to the [guide](../README.md#guide).
EOF
# A fixture with one problem of each kind, each on its own line.
cat > "$tmp/bad/README.md" <<'EOF'
# Guide

```sh
rpr trian --config x.yaml
rpr eval --no-such-flag --out x
rpr train --set train.lrr=1
```

A link to [nowhere](docs/missing.md), to [a missing heading](docs/page.md#no-such-heading).
An undeclared key `loader.mirror_probability`; a flag in prose `rpr pairs compare --no-plots`.
EOF
cp "$tmp/good/docs/page.md" "$tmp/bad/docs/page.md"

status=0
if ! out="$("$py" "$here/scripts/check_docs.py" --root "$tmp/good" --rpr "$rpr" 2>&1)"; then
  echo "check_docs self-test: the good fixture was rejected:"; echo "$out"; status=1
fi
if out="$("$py" "$here/scripts/check_docs.py" --root "$tmp/bad" --rpr "$rpr" 2>&1)"; then
  echo "check_docs self-test: the bad fixture passed"; status=1
fi
for expected in "README.md:4: \`rpr trian\`: no such subcommand" \
  "README.md:5: \`rpr eval\`: flag --no-such-flag is not in its --help" \
  "README.md:6: config key \`train.lrr\` is not declared" \
  "README.md:9: link docs/missing.md: no such file" \
  "README.md:9: link docs/page.md#no-such-heading: docs/page.md has no heading" \
  "README.md:10: config key \`loader.mirror_probability\` is not declared" \
  "README.md:10: \`rpr pairs compare\`: flag --no-plots is not in its --help"; do
  if ! grep -qF -- "$expected" <<<"$out"; then
    echo "check_docs self-test: missing the problem '$expected' in:"; echo "$out"; status=1
  fi
done
[ "$status" = 0 ] && echo "check_docs self-test: passed"
exit "$status"
