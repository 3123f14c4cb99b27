#!/usr/bin/env bash
# Builds and runs every test: installs what is missing, builds the release
# preset and runs CTest (unit, integration, end-to-end, packaging, deploy
# checks), after bounded libFuzzer runs of the mesh and BVH parsers (clang).
#   SAMP_FUZZ_SECONDS  seconds per fuzz target (default 60; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Let ccache share hits between checkouts in different folders (CI clones).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

scripts/install-deps.sh

fuzz_seconds="${SAMP_FUZZ_SECONDS:-60}"
if [ "$fuzz_seconds" -gt 0 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs" --target mesh_import_fuzzer bvh_parse_fuzzer
  SAMP_FUZZ_SECONDS="$fuzz_seconds" ctest --test-dir build/fuzz --output-on-failure
fi

cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
# The CTest summary is the last thing printed.
ctest --test-dir build/release --output-on-failure -j "$jobs" --timeout 900
