#!/usr/bin/env bash
# Installs every Debian 12 package the project needs, and nothing already
# there. Idempotent; needs root (or sudo). The one list of build and test
# dependencies: used by the README commands, .ci/run and the Dockerfile.
#
#   scripts/install-deps.sh          build + test + demo (a developer machine, CI)
#   scripts/install-deps.sh build    only what building the server needs (Docker build stage)
set -euo pipefail

profile="${1:-all}"

build_packages=(
  g++ cmake ninja-build ccache pkg-config
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libabsl-dev libeigen3-dev libcgal-dev libtinygltf-dev librecast-dev
  libminizip-dev zlib1g-dev libssl-dev nlohmann-json3-dev libcairo2-dev fonts-dejavu-core
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev
  clang libclang-rt-14-dev   # libFuzzer
  sweethome3d-furniture      # the CC0 furniture of the demo scene
  assimp-testmodels          # CMU BVH clips for the BVH import tests
  procps                     # pkill/pgrep for the end-to-end scripts
  openssl                    # scripts/make-test-certs.sh: the TLS tests' certificates
  libtorch-dev libopenblas0-pthread  # the reference engine (tests, benchmarks), with a real BLAS
)

case "$profile" in
  all) wanted=("${build_packages[@]}" "${test_packages[@]}") ;;
  build) wanted=("${build_packages[@]}") ;;
  *) echo "usage: $0 [all|build]" >&2; exit 2 ;;
esac

missing=()
for pkg in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#wanted[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
