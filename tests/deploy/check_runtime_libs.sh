#!/usr/bin/env bash
# Usage: check_runtime_libs.sh SERVER_BINARY RUNTIME_PACKAGES_FILE DOCKERFILE
# Fails unless (1) the Dockerfile's final stage installs the runtime package
# list, and (2) every shared library `ldd` resolves for the binary belongs to
# one of those packages or to a package they depend on (what apt installs).
set -euo pipefail
binary=$1 list=$2 dockerfile=$3

grep -q 'runtime-packages.txt' "$dockerfile" || { echo "FAIL: $dockerfile does not install $list"; exit 1; }
mapfile -t runtime < <(grep -v '^[[:space:]]*#' "$list" | sed 's/[[:space:]]//g' | grep -v '^$')
[ ${#runtime[@]} -gt 0 ] || { echo "FAIL: empty $list"; exit 1; }

# Everything apt would install for the list: the packages and their
# dependency closure (Depends/PreDepends only, as --no-install-recommends).
closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts \
            --no-breaks --no-replaces --no-enhances "${runtime[@]}" 2>/dev/null \
          | grep -v '^ ' | sed 's/:amd64$//' | sort -u)
for p in "${runtime[@]}"; do
  grep -qx "$p" <<<"$closure" || { echo "FAIL: runtime package '$p' unknown to apt"; exit 1; }
done

if ldd "$binary" | grep -q 'not found'; then
  ldd "$binary" | grep 'not found'; echo "FAIL: unresolved libraries"; exit 1
fi
mapfile -t libs < <(ldd "$binary" | awk '/=>/ {print $3} !/=>/ && $1 ~ /^\// {print $1}' | sort -u)
[ ${#libs[@]} -gt 0 ] || { echo "FAIL: ldd listed no libraries"; exit 1; }

# Owner of every path dpkg knows, in one dpkg call (one call per library
# takes ~0.4 s each). With merged /usr a library may be registered under
# /lib, /usr/lib or its resolved name: ask for all of them.
candidates() {
  local lib=$1
  printf '%s\n' "$lib" "$(readlink -f "$lib")" "${lib/#\/lib\//\/usr\/lib\/}" "${lib/#\/usr\/lib\//\/lib\/}"
}
declare -A owner_of=()
while IFS= read -r line; do
  owner=${line%%: *}
  owner_of[${line#*: }]=${owner%%:*}
done < <(for lib in "${libs[@]}"; do candidates "$lib"; done | sort -u | xargs dpkg -S 2>/dev/null || true)

status=0
for lib in "${libs[@]}"; do
  owner=""
  while IFS= read -r candidate; do
    owner=${owner_of[$candidate]:-}
    [ -n "$owner" ] && break
  done < <(candidates "$lib")
  if [ -z "$owner" ]; then
    echo "FAIL: no Debian package owns $lib"; status=1; continue
  fi
  if ! grep -qx "$owner" <<<"$closure"; then
    echo "FAIL: $lib comes from '$owner', which the image does not install"; status=1
  fi
done

[ $status -eq 0 ] && echo "OK: ${#libs[@]} shared libraries, all provided by ${#runtime[@]} runtime packages"
exit $status
