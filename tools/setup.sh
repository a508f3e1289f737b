#!/usr/bin/env bash
# Installs what fsdiff needs (Debian 12 packages, only those missing),
# configures once and builds incrementally. Safe to run again: it then does
# no work beyond ninja's up-to-date check.
#
#   tools/setup.sh [release|asan]     (default: release) -> build/<name>/
set -euo pipefail
cd "$(dirname "$0")/.."

config=${1:-release}
packages=(cmake ninja-build g++ pkg-config libembree-dev libtbb-dev libopenimageio-dev
          libtinygltf-dev nlohmann-json3-dev libstb-dev libglm-dev catch2 libcli11-dev libhwy-dev)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}" >&2
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

dir=build/$config
case $config in
    release) flags=(-DCMAKE_BUILD_TYPE=Release) ;;
    asan) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFSDIFF_SANITIZE=ON -DFSDIFF_BUILD_BENCHMARKS=OFF) ;;
    *) echo "setup: unknown configuration '$config' (expected release or asan)" >&2; exit 2 ;;
esac
if [ ! -f "$dir/build.ninja" ]; then
    cmake -S . -B "$dir" -G Ninja -DFSDIFF_WERROR=ON "${flags[@]}" >&2
fi
cmake --build "$dir" >&2
