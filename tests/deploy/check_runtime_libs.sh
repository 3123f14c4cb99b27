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
status=0
checked=0
while read -r lib; do
  [ -n "$lib" ] || continue
  owner=""
  for candidate in "$lib" "$(readlink -f "$lib")" "${lib/#\/lib\//\/usr\/lib\/}" "${lib/#\/usr\/lib\//\/lib\/}"; do
    owner=$(dpkg -S "$candidate" 2>/dev/null | head -1 | cut -d: -f1) && [ -n "$owner" ] && break
  done
  if [ -z "$owner" ]; then
    echo "FAIL: no Debian package owns $lib"; status=1; continue
  fi
  if ! grep -qx "$owner" <<<"$closure"; then
    echo "FAIL: $lib comes from '$owner', which the image does not install"; status=1
  fi
  checked=$((checked + 1))
done < <(ldd "$binary" | awk '/=>/ {print $3} !/=>/ && $1 ~ /^\// {print $1}' | sort -u)

[ $checked -gt 0 ] || { echo "FAIL: ldd listed no libraries"; exit 1; }
[ $status -eq 0 ] && echo "OK: $checked shared libraries, all provided by ${#runtime[@]} runtime packages"
exit $status
