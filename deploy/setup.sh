#!/usr/bin/env bash
# Installs every Debian 12 package ClearFlow needs (idempotent: a no-op when all are present)
# and builds the project into build/ (binaries in build/bin/).
#   deploy/setup.sh                  install + configure + build (Release)
#   deploy/setup.sh --no-build       install only
#   deploy/setup.sh --test-packages  also what only the tests need (deploy/test.sh passes it)
#   deploy/setup.sh --fuzz-packages  also clang 14 and libFuzzer (the CLEARFLOW_FUZZ build)
# CLEARFLOW_SANITIZE=address,undefined builds an instrumented tree into build-asan/ instead
# (RelWithDebInfo); CLEARFLOW_FUZZ=1 installs the fuzz packages and builds the libFuzzer
# targets into build-fuzz/ (clang++-14, -DCLEARFLOW_FUZZ=ON; `ctest --test-dir build-fuzz -L
# fuzz` runs them). CLEARFLOW_BUILD_DIR overrides the folder either way.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=1
test_packages=0
fuzz_packages=0
fuzz=0
case "${CLEARFLOW_FUZZ:-}" in 1|ON|on|yes) fuzz=1; fuzz_packages=1 ;; esac
for arg in "$@"; do
  case "$arg" in
    --no-build) build=0 ;;
    --test-packages) test_packages=1 ;;
    --fuzz-packages) fuzz_packages=1 ;;
    *) echo "setup: unknown option '$arg' (--no-build, --test-packages, --fuzz-packages)" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libspectra-dev libboost-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libpng-dev zlib1g-dev
  libegl-dev libgl-dev libgles-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  libcli11-dev nlohmann-json3-dev
  libembree-dev
  python3 python3-grpcio python3-protobuf
  nodejs
)
# Only for the tests: the live view page in a real browser (tests/e2e/live_view_browser_test.py).
if [ "$test_packages" -eq 1 ]; then packages+=(chromium); fi
# Only for the fuzz build: clang with libFuzzer and the sanitizer runtimes, its OpenMP.
if [ "$fuzz_packages" -eq 1 ]; then packages+=(clang-14 libclang-rt-14-dev llvm-14 libomp-14-dev); fi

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

[ "$build" -eq 1 ] || exit 0

if [ "$fuzz" -eq 1 ]; then
  build_dir="${CLEARFLOW_BUILD_DIR:-$here/build-fuzz}"
  cmake -S "$here" -B "$build_dir" -G Ninja -DCLEARFLOW_FUZZ=ON \
    -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
  cmake --build "$build_dir" -j "${CLEARFLOW_JOBS:-2}"
  exit 0
fi

sanitize="${CLEARFLOW_SANITIZE:-}"
extra=()
# ccache, where installed, makes a rebuild after a small change seconds instead of minutes.
command -v ccache >/dev/null && extra+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [ -n "$sanitize" ]; then
  build_dir="${CLEARFLOW_BUILD_DIR:-$here/build-asan}"
  build_type="${CLEARFLOW_BUILD_TYPE:-RelWithDebInfo}"
  # -O1: ASan's recommended level (readable reports) and a cold build about half as long as -O2.
  extra+=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG")
else
  build_dir="${CLEARFLOW_BUILD_DIR:-$here/build}"
  build_type="${CLEARFLOW_BUILD_TYPE:-Release}"
fi
werror="OFF"
[ -n "${CI:-}" ] && werror="ON"
cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
  -DCLEARFLOW_WERROR="$werror" -DCLEARFLOW_SANITIZE="$sanitize" \
  -DCLEARFLOW_BUILD_BENCH="$([ -n "$sanitize" ] && echo OFF || echo ON)" "${extra[@]}" >/dev/null
cmake --build "$build_dir" -j "${CLEARFLOW_JOBS:-2}"
