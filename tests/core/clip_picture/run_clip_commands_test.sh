#!/usr/bin/env bash
# A clip file through the commands: samp-clip-to-bvh writes a BVH of all its
# frames, and samp-clip-picture draws both the clip and that BVH.
set -euo pipefail
make_clip="$1"
to_bvh="$2"
picture="$3"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$make_clip" "$out/test.sampclip"
"$to_bvh" "$out/test.sampclip" "$out/test.bvh"
head -n 2 "$out/test.bvh" | grep -q '^ROOT pelvis$'
grep -q '^Frames: 60$' "$out/test.bvh"
"$picture" --figures=5 "$out/test.sampclip" "$out/clip.svg"
"$picture" --figures=5 "$out/test.bvh" "$out/bvh.svg"
for svg in "$out/clip.svg" "$out/bvh.svg"; do
  figures=$(grep -c '<g class="figure"' "$svg")
  if [[ "$figures" != 5 ]]; then
    echo "$svg: expected 5 figures, found $figures" >&2
    exit 1
  fi
done
# The BVH carries the clip's motion: both pictures draw the same root path.
path() { grep -o 'class="root-path"[^>]*points="[^"]*"' "$1" | sed 's/.*points=//'; }
if [[ "$(path "$out/clip.svg")" != "$(path "$out/bvh.svg")" ]]; then
  echo "root paths differ between the clip and its BVH" >&2
  exit 1
fi
