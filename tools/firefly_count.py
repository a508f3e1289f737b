#!/usr/bin/env python3
"""Fireflies on a radio map: shadow cells brighter than the brightest lit cell.

    python3 tools/firefly_count.py SCENE.gltf PLANE [--spp N] [--seeds A-B] [--fsdiff BIN]
        [-- EXTRA RENDER ARGS]

Renders PLANE with --no-diffraction (which cells are in geometric shadow),
then once per seed with the extra arguments and --stats, and prints per
seed: the shadow cells brighter than the brightest lit cell, the brightest
shadow cell over the brightest lit one, `sample_max_over_mean` from the
stats, and the render seconds. Issue 11's criterion: none at 32 paths per
cell on scenes/radio_building.gltf.

Needs numpy and the OpenEXR Python package (`pip install numpy OpenEXR`, in a
venv of its own); neither building nor testing fsdiff needs them.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import OpenEXR


def render(fsdiff, scene, plane, out, args):
    subprocess.run([fsdiff, "render", scene, "--irradiance-plane", plane, "-o", out, "-q", *args],
                   check=True)
    with OpenEXR.File(out) as f:
        return np.array(f.channels()["E"].pixels, dtype=np.float64)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("plane")
    ap.add_argument("--spp", type=int, default=32)
    ap.add_argument("--seeds", default="1-8")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    first, last = (int(v) for v in a.seeds.split("-"))
    with tempfile.TemporaryDirectory() as tmp:
        out, stats = os.path.join(tmp, "map.exr"), os.path.join(tmp, "stats.json")
        shadow = render(a.fsdiff, a.scene, a.plane, out, ["--spp", "16", "--no-diffraction"]) == 0
        total = 0
        for seed in range(first, last + 1):
            e = render(a.fsdiff, a.scene, a.plane, out,
                       ["--spp", str(a.spp), "--seed", str(seed), "--stats", stats, *extra])
            with open(stats) as f:
                st = json.load(f)
            lit = e[~shadow].max()
            over = int((e[shadow] > lit).sum())
            total += over
            print("seed %d: %d shadow cells over the brightest lit; brightest shadow / lit %.2g; "
                  "sample_max_over_mean %.0f; render %.1f s" %
                  (seed, over, e[shadow].max() / lit, st["sample_max_over_mean"],
                   st["seconds"]["render"]))
        print("%d in all over %d seeds" % (total, last - first + 1))


if __name__ == "__main__":
    main()
