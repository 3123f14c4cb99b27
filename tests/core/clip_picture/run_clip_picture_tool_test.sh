#!/usr/bin/env bash
# samp-clip-picture on a CMU clip: exits 0 and writes an SVG with the
# requested number of figures.
set -euo pipefail
tool="$1"
bvh="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$tool" --figures=9 "$bvh" "$out/clip.svg"
figures=$(grep -c '<g class="figure"' "$out/clip.svg")
if [[ "$figures" != 9 ]]; then
  echo "expected 9 figures, found $figures" >&2
  exit 1
fi
tail -n 1 "$out/clip.svg" | grep -q '^</svg>$'
# A missing input fails with a message, not a crash.
if "$tool" "$out/missing.bvh" "$out/x.svg" 2>"$out/err"; then
  echo "missing input accepted" >&2
  exit 1
fi
grep -q "cannot open BVH file" "$out/err"
