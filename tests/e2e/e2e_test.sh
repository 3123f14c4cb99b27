#!/usr/bin/env bash
# End to end with real processes: starts samp-server on a free port, waits
# until samp-healthcheck reports SERVING, drives the `samp` CLI (set-scene from
# OBJ files written here, plan, error cases, and demo when the furniture
# library is installed), then sends SIGTERM and expects exit status 0 within
# the grace period. The server is always killed on the way out; every wait is
# bounded.
#
# Usage: e2e_test.sh SAMP_SERVER SAMP_HEALTHCHECK SAMP FURNITURE_LIBRARY
set -euo pipefail

server_bin=$1
health_bin=$2
samp_bin=$3
library=$4
readonly grace_seconds=5

work=$(mktemp -d "${TMPDIR:-/tmp}/samp-e2e.XXXXXX")
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then
    kill -KILL "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "FAIL: $*" >&2
  if [[ -f "$work/server.err" ]]; then
    echo "--- samp-server stderr:" >&2
    tail -n 40 "$work/server.err" >&2
  fi
  exit 1
}

# Runs the CLI with a time limit; sets $out, $err and $rc, never exits.
run_samp() {
  set +e
  timeout 300 "$samp_bin" "$@" >"$work/out" 2>"$work/err"
  rc=$?
  set -e
  out=$(cat "$work/out")
  err=$(cat "$work/err")
}

expect_rc() {
  local want=$1 what=$2
  if [[ $rc -ne $want ]]; then
    echo "--- stdout:"; echo "$out"; echo "--- stderr:"; echo "$err"
    fail "$what: exit status $rc, want $want"
  fi
}

expect_in() {
  local text=$1 pattern=$2 what=$3
  grep -qE -- "$pattern" <<<"$text" || { echo "$text"; fail "$what: no line matching /$pattern/"; }
}

# --- start the server -------------------------------------------------------
"$server_bin" --host=127.0.0.1 --port=0 --shutdown_grace_seconds=$grace_seconds \
  >"$work/server.out" 2>"$work/server.err" &
server_pid=$!

port=""
for _ in $(seq 300); do  # 30 s
  port=$(sed -n 's/^samp-server listening on .*:\([0-9][0-9]*\)$/\1/p' "$work/server.out")
  [[ -n "$port" ]] && break
  kill -0 "$server_pid" 2>/dev/null || fail "samp-server exited before listening"
  sleep 0.1
done
[[ -n "$port" ]] || fail "no 'samp-server listening on' line within 30 s"
address="127.0.0.1:$port"
echo "server on $address (pid $server_pid)"

healthy=0
for _ in $(seq 60); do  # about 30 s
  if timeout 10 "$health_bin" --address="$address" --timeout_seconds=1 >"$work/health" 2>&1; then
    healthy=1
    break
  fi
  sleep 0.5
done
[[ $healthy -eq 1 ]] || fail "samp-healthcheck never succeeded: $(cat "$work/health")"
echo "healthcheck: $(cat "$work/health")"

# --- usage errors -------------------------------------------------------------
run_samp
expect_rc 2 "samp without arguments"
expect_in "$err" "^Usage:" "usage text"
run_samp plan --server "$address" --scene x --from 0,0 --to 1,0,1
expect_rc 2 "plan with a 2-component --from"
expect_in "$err" "--from" "usage error names the argument"
run_samp help
expect_rc 0 "samp help"
expect_in "$out" "samp set-scene --server ADDR --object SPEC" "help text"

# --- set-scene from OBJ files -------------------------------------------------
# Prints an OBJ box: six outward-facing quads.
write_box() {
  local x0=$1 y0=$2 z0=$3 x1=$4 y1=$5 z1=$6
  local i
  for i in 0 1 2 3 4 5 6 7; do
    echo "v $(( i & 1 ? x1 : x0 )) $(( i & 2 ? y1 : y0 )) $(( i & 4 ? z1 : z0 ))"
  done
  printf 'f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n'
}
# Centimetres: a 6 x 6 m floor slab with its top at y = 0 and, across the
# middle, a wall 0.5 m thick and 4 m long that the path must walk around.
write_box -300 -10 -300 300 0 300 >"$work/floor.obj"
write_box -25 0 -200 25 100 200 >"$work/wall.obj"
objects=(--object "id=floor,category=floor,file=$work/floor.obj,unit_scale=0.01"
         --object "id=wall,category=obstacle,file=$work/wall.obj,unit_scale=0.01")

run_samp set-scene --server "$address" "${objects[@]}"
expect_rc 0 "set-scene"
echo "$out"
scene_id=$(sed -n 's/^scene_id: //p' <<<"$out")
[[ -n "$scene_id" ]] || fail "set-scene printed no scene_id"
expect_in "$out" "^already_present: false$" "first upload"
expect_in "$out" "^triangle_count: 24$" "triangle count"
expect_in "$out" "^repairs: 2$" "repair reports"
expect_in "$out" "^  wall: triangles 12 -> 12" "repair report of the wall"

run_samp set-scene --server "$address" "${objects[@]}"
expect_rc 0 "set-scene again"
expect_in "$out" "^scene_id: $scene_id$" "same scene, same id"
expect_in "$out" "^already_present: true$" "second upload"

# --- plan ---------------------------------------------------------------------
run_samp plan --server "$address" --scene "$scene_id" --from -2,0,0 --to 2,0,0
expect_rc 0 "plan"
echo "$out"
expect_in "$out" "^partial: false$" "reachable goal"
waypoints=$(sed -n 's/^waypoints: //p' <<<"$out")
(( waypoints >= 3 )) || fail "plan: $waypoints waypoints; the wall forces a detour"
length=$(sed -n 's/^length: //p' <<<"$out")
awk -v l="$length" 'BEGIN { exit !(l > 5.6 && l < 12) }' \
  || fail "plan: length $length, want a detour around the wall (5.6 .. 12 m)"

run_samp plan --server "$address" --scene no-such-scene --from -2,0,0 --to 2,0,0
expect_rc 1 "plan in an unknown scene"
expect_in "$err" "^error: NOT_FOUND: " "unknown scene"

run_samp plan --server "$address" --scene "$scene_id" --from -2,0,0 --to 40,0,0
expect_rc 1 "plan to a goal outside the scene"
expect_in "$err" "^error: INVALID_ARGUMENT: .*goal" "goal outside the scene"

# --- demo ---------------------------------------------------------------------
if [[ -f "$library" ]]; then
  run_samp demo --server "$address" --library "$library" --timeout 120 --out_dir "$work/demo"
  echo "$out"
  expect_rc 0 "demo"
  expect_in "$out" "^same scene_id: true$" "demo: idempotent upload"
  expect_in "$out" "^already_present: true$" "demo: second upload"
  expect_in "$out" "^refused as expected: error: INVALID_ARGUMENT: .*goal" "demo: bad request"
  paths=$(grep -c "^waypoints: " <<<"$out" || true)
  (( paths >= 5 )) || fail "demo planned $paths paths, want at least 5"
  # The character part: the summary line, and both outputs written.
  expect_in "$out" "^  tasks reached: [0-9]+ of 3" "demo: motion summary"
  [[ -s "$work/demo/demo.bvh" ]] || fail "demo wrote no $work/demo/demo.bvh"
  [[ -s "$work/demo/top_view.png" ]] || fail "demo wrote no $work/demo/top_view.png"
else
  echo "SKIP demo: no furniture library at $library"
fi

# --- graceful shutdown ----------------------------------------------------------
kill -TERM "$server_pid"
stopped=0
for _ in $(seq $(( (grace_seconds + 10) * 10 ))); do
  if ! kill -0 "$server_pid" 2>/dev/null; then stopped=1; break; fi
  sleep 0.1
done
[[ $stopped -eq 1 ]] || fail "samp-server still running $(( grace_seconds + 10 )) s after SIGTERM"
set +e
wait "$server_pid"
server_rc=$?
set -e
server_pid=""
[[ $server_rc -eq 0 ]] || fail "samp-server exited $server_rc after SIGTERM, want 0"
echo "PASS: samp-server stopped with status 0 after SIGTERM"
