#!/usr/bin/env bash
# The main job: installs what is missing, builds the release preset, starts
# samp-server (with the shipped models) on a free loopback port, and runs the
# demo client scenario on the shipped demo room: upload the scene, plan paths,
# then a character that sits on the sofa, stands up and lies on the bed, its
# motion written as BVH and a top-view PNG under out/demo/ (or $SAMP_DEMO_OUT).
# Stops the server with SIGTERM (graceful drain) at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target samp-server samp-healthcheck samp | grep -v "^\[" || true

bin=build/release
log=$(mktemp)
"$bin/server/samp-server" --host=127.0.0.1 --port=0 >"$log" 2>&1 &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true; wait $server_pid 2>/dev/null || true; rm -f "$log"' EXIT

port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's/^samp-server listening on .*:\([0-9]*\)$/\1/p' "$log" | head -1)
  [ -n "$port" ] && break
  kill -0 $server_pid 2>/dev/null || { cat "$log"; echo "samp-server exited" >&2; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { cat "$log"; echo "samp-server did not report its port" >&2; exit 1; }
"$bin/server/samp-healthcheck" --address="127.0.0.1:$port" --timeout_seconds=10

out_dir=${SAMP_DEMO_OUT:-out/demo}
"$bin/client/cli/samp" demo --server "127.0.0.1:$port" --out_dir "$out_dir"

kill -TERM $server_pid
wait $server_pid
trap 'rm -f "$log"' EXIT
echo "--- server log ---"
cat "$log"
echo "--- outputs ---"
echo "motion (BVH, 30 fps): $(realpath "$out_dir/demo.bvh")"
echo "top view (PNG):       $(realpath "$out_dir/top_view.png")"
