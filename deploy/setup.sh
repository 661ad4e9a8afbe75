#!/usr/bin/env bash
# Installs every Debian 12 package ClearFlow needs (idempotent: a no-op when all are present)
# and builds the project into build/ (binaries in build/bin/).
#   deploy/setup.sh            install + configure + build (Release)
#   deploy/setup.sh --no-build install only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ninja-build pkg-config
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libboost-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libpng-dev zlib1g-dev
  libegl-dev libgl-dev libgles-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  libcli11-dev nlohmann-json3-dev
  libembree-dev
  python3 python3-grpcio python3-protobuf
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq -o DPkg::Lock::Timeout=600
  $sudo_cmd apt-get install -y -qq -o DPkg::Lock::Timeout=600 --no-install-recommends "${missing[@]}"
fi

[ "${1:-}" = "--no-build" ] && exit 0

build_type="${CLEARFLOW_BUILD_TYPE:-Release}"
werror="OFF"
[ -n "${CI:-}" ] && werror="ON"
cmake -S "$here" -B "$here/build" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
  -DCLEARFLOW_WERROR="$werror" >/dev/null
cmake --build "$here/build" -j "${CLEARFLOW_JOBS:-2}"
