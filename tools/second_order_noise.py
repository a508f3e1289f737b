#!/usr/bin/env python3
"""Second-order edge connections on a radio map, side by side with first order.

    python3 tools/second_order_noise.py SCENE.gltf PLANE [--spp N] [--fsdiff BIN]
        [-- EXTRA RENDER ARGS]

Renders the irradiance plane PLANE of SCENE with --no-diffraction (which
cells are in geometric shadow), then with `--connections mis` at
`--connection-order 1` and `2`, seeds 1 and 2 each, in one run. Among the
shadow cells that first order left at 0 in both seeds (the cells light
reaches only through two or more edges: behind a building, over its roof,
round two of its corners) it prints how many each order left at 0 in a
seed, the median |10 log10(E1 / E2)| between the seeds where both are lit,
and the median level (dB re 1 W m^-2); for the other shadow cells, the
same; and the CPU seconds (user + system of the children) of each order's
two renders.

Needs numpy and the OpenEXR Python package (`pip install numpy OpenEXR`, in a
venv of its own); neither building nor testing fsdiff needs them.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile

import numpy as np
import OpenEXR


def render(fsdiff, scene, plane, out, args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([fsdiff, "render", scene, "--irradiance-plane", plane, "-o", out, "-q", *args],
                   check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with OpenEXR.File(out) as f:
        e = np.array(f.channels()["E"].pixels, dtype=np.float64)
    return e, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def describe(label, cells, e1, e2):
    both = cells & (e1 > 0) & (e2 > 0)
    zero = int((cells & ((e1 == 0) | (e2 == 0))).sum())
    if both.sum() == 0:
        return "%s: 0 in a seed %d of %d" % (label, zero, cells.sum())
    d = np.abs(10 * np.log10(e1[both] / e2[both]))
    level = 10 * np.log10(0.5 * (e1[both] + e2[both]))
    return "%s: 0 in a seed %d of %d; median seed-to-seed %.2f dB; median level %.1f dB" % (
        label, zero, cells.sum(), np.median(d), np.median(level))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("plane")
    ap.add_argument("--spp", type=int, default=64)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "map.exr")
        off, _ = render(a.fsdiff, a.scene, a.plane, out, ["--spp", "16", "--no-diffraction", *extra])
        shadow = off == 0
        runs = {}
        for order in (1, 2):
            maps, cpu = [], 0.0
            for seed in (1, 2):
                e, c = render(a.fsdiff, a.scene, a.plane, out,
                              ["--spp", str(a.spp), "--seed", str(seed), "--connections", "mis",
                               "--connection-order", str(order), *extra])
                maps.append(e)
                cpu += c
            runs[order] = (maps, cpu)
    (f1, f2), _ = runs[1]
    deep = shadow & (f1 == 0) & (f2 == 0)
    rest = shadow & ~deep
    print("%s %s, %d paths per cell, %d shadow cells: %d that first order leaves at 0" %
          (a.scene, a.plane, a.spp, shadow.sum(), deep.sum()))
    for order in (1, 2):
        (e1, e2), cpu = runs[order]
        print("order %d (%.1f CPU s for two seeds)" % (order, cpu))
        print("  " + describe("cells first order leaves at 0", deep, e1, e2))
        print("  " + describe("the other shadow cells", rest, e1, e2))


if __name__ == "__main__":
    main()
