#!/usr/bin/env bash
# Renders the same scenes with two fsdiff binaries, alternately, and prints
# each run's CPU seconds (user + system, all threads) and wall seconds: a
# side-by-side check that a change costs no speed (docs/BENCHMARKS.md).
#
#   tools/bench/compare_builds.sh OLD_FSDIFF NEW_FSDIFF [REPEATS]
set -euo pipefail
old=$(realpath "$1") new=$(realpath "$2") repeats=${3:-3}
cd "$(dirname "$0")/../.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The slit's far-field plane, light-traced (the slit test's estimator): a
# copy of the scene with the plane's light_tracing switched on.
sed 's/"name": "far_field",/"name": "far_field", "light_tracing": true,/' scenes/slit.gltf \
    >"$out/slit_lt.gltf"
cp scenes/slit.bin "$out/"
grep -q '"light_tracing": true' "$out/slit_lt.gltf"
cases=(
    "cornell camera|scenes/cornell_box.gltf --spp 64 --resolution 256x256"
    "radio map, diffraction|scenes/radio_building.gltf --irradiance-plane map --spp 256"
    "slit, light tracing|$out/slit_lt.gltf --irradiance-plane far_field --spp 4096"
)
printf '%-24s %-4s %10s %10s\n' case build cpu_s wall_s
for c in "${cases[@]}"; do
    name=${c%%|*} args=${c#*|}
    for ((i = 0; i < repeats; ++i)); do
        for build in old new; do
            bin=$old
            [ $build = new ] && bin=$new
            # shellcheck disable=SC2086
            t=$( { /usr/bin/time -f '%U %S %e' "$bin" render $args --threads 2 -q \
                     -o "$out/$build.exr" >/dev/null; } 2>&1 | tail -1)
            read -r u s e <<<"$t"
            printf '%-24s %-4s %10.2f %10.2f\n' "$name" $build "$(awk "BEGIN { print $u + $s }")" "$e"
        done
    done
done
