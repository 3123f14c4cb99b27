#!/usr/bin/env bash
# Installs the client component of a SAMP build into a temporary prefix, then
# configures, builds and runs tests/consumer against that prefix only. gRPC
# and protobuf lookups are disabled in the consumer: the package must not
# need them. Then installs the cli component and runs the installed tool.
#
# Usage: run_consumer_test.sh CMAKE BUILD_DIR GENERATOR EXPECTED_VERSION
set -euo pipefail

cmake_bin=$1
build_dir=$2
generator=$3
expected_version=$4
source_dir=$(cd "$(dirname "$0")" && pwd)

work=$(mktemp -d "${TMPDIR:-/tmp}/samp-consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

"$cmake_bin" --install "$build_dir" --prefix "$work/prefix" --component client >"$work/install.log" \
  || { cat "$work/install.log"; fail "cmake --install of the client component"; }

config=$(find "$work/prefix" -name sampConfig.cmake -print -quit)
[[ -n "$config" ]] || fail "sampConfig.cmake was not installed"
targets_dir=$(dirname "$config")
for f in sampConfigVersion.cmake sampTargets.cmake; do
  [[ -f "$targets_dir/$f" ]] || fail "$f missing next to sampConfig.cmake"
done
# A shared library's private dependencies must not leak into its exported
# interface (as \$<LINK_ONLY:...> or otherwise). CMake may still record the
# private shared gRPC::grpc++ in IMPORTED_LINK_DEPENDENT_LIBRARIES: that is
# only an -rpath-link hint, ignored when the consumer has no such target.
if grep -E -n 'INTERFACE_(LINK_LIBRARIES|INCLUDE_DIRECTORIES|COMPILE)' \
    "$targets_dir"/sampTargets*.cmake | grep -E 'gRPC|protobuf|absl|LINK_ONLY|samp_proto'; then
  fail "the exported interface of samp::client names private dependencies"
fi
if grep -F -n -e "$build_dir" -e "$(dirname "$(dirname "$source_dir")")/" \
    "$targets_dir"/sampTargets*.cmake "$config"; then
  fail "the installed package refers to the source or build tree"
fi
for h in client.h export.h version.h; do
  [[ -f "$work/prefix/include/samp/client/$h" ]] || fail "include/samp/client/$h not installed"
done

"$cmake_bin" -S "$source_dir" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_gRPC=ON -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON --no-warn-unused-cli \
  >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configuring the consumer"; }
"$cmake_bin" --build "$work/build" >"$work/build.log" 2>&1 \
  || { cat "$work/build.log"; fail "building the consumer"; }

set +e
output=$(timeout 60 "$work/build/samp_consumer" 2>&1)
status=$?
set -e
echo "$output"
[[ $status -eq 0 ]] || fail "samp_consumer exited $status"
grep -qx "samp client version $expected_version" <<<"$output" || fail "version line missing"
grep -q "PlanPath error: UNAVAILABLE" <<<"$output" || fail "expected UNAVAILABLE"
# The CLI installs next to the library and finds it through its RPATH.
"$cmake_bin" --install "$build_dir" --prefix "$work/prefix" --component cli >"$work/install-cli.log" \
  || { cat "$work/install-cli.log"; fail "cmake --install of the cli component"; }
timeout 30 "$work/prefix/bin/samp" help >"$work/help.txt" 2>&1 \
  || { cat "$work/help.txt"; fail "the installed samp tool does not run"; }
grep -q "^Usage:" "$work/help.txt" || fail "the installed samp tool printed no usage"
echo "PASS: consumer built against $work/prefix; installed samp runs"
