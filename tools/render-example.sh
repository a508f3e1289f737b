#!/usr/bin/env bash
# Sets up (tools/setup.sh), then renders the default example scene, the
# Cornell box, to out/cornell_box.exr with a PNG preview beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh release
mkdir -p out
build/release/fsdiff render scenes/cornell_box.gltf -o out/cornell_box.exr \
    --preview out/cornell_box.png --stats out/cornell_box.json "$@"
