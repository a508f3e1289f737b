#!/usr/bin/env python3
"""Seed-to-seed noise of a radio map in its geometric shadows (issue 11's measure).

    python3 tools/shadow_noise.py SCENE.gltf PLANE [--spp N] [--fsdiff BIN] [-- EXTRA RENDER ARGS]

Renders the irradiance plane PLANE of SCENE three times: once with
--no-diffraction (which cells are in geometric shadow: E = 0 there), and
twice with diffraction, seeds 1 and 2. Among the shadow cells that either
diffracting run lit, in bands of their level (the mean of the two runs,
dB re 1 W m^-2), it prints the fraction of cells each run left at 0 and the
median |10 log10(E1 / E2)|: the noise a user sees between two renders. It
also prints the CPU seconds (user + system of the children) of the two
diffracting renders.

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

BANDS = ((-60, -40), (-80, -60), (-100, -80), (-120, -100))


def render(fsdiff, scene, plane, out, spp, seed, extra):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([fsdiff, "render", scene, "--irradiance-plane", plane, "--spp", str(spp),
                    "--seed", str(seed), "-o", out, "-q", *extra], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with OpenEXR.File(out) as f:
        e = np.array(f.channels()["E"].pixels, dtype=np.float64)
    return e, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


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
    a.extra = extra
    with tempfile.TemporaryDirectory() as tmp:
        off, _ = render(a.fsdiff, a.scene, a.plane, os.path.join(tmp, "off.exr"), 4, 0,
                        ["--no-diffraction", *a.extra])
        e1, c1 = render(a.fsdiff, a.scene, a.plane, os.path.join(tmp, "a.exr"), a.spp, 1, a.extra)
        e2, c2 = render(a.fsdiff, a.scene, a.plane, os.path.join(tmp, "b.exr"), a.spp, 2, a.extra)
    shadow = (off == 0) & ((e1 > 0) | (e2 > 0))
    level = 10 * np.log10(np.maximum(0.5 * (e1 + e2), 1e-300))
    print("%s %s, %d paths per cell: %d shadow cells lit by diffraction; %.1f CPU s for the two "
          "seeds" % (a.scene, a.plane, a.spp, shadow.sum(), c1 + c2))
    for lo, hi in BANDS:
        band = shadow & (level >= lo) & (level < hi)
        both = band & (e1 > 0) & (e2 > 0)
        d = np.abs(10 * np.log10(e1[both] / e2[both]))
        zero = 0.5 * (((e1 == 0) & band).sum() + ((e2 == 0) & band).sum()) / max(band.sum(), 1)
        print("  [%4d, %4d) dB: %5d cells, %4.0f %% left at 0, median seed-to-seed %5.1f dB"
              % (lo, hi, band.sum(), 100 * zero, np.median(d) if d.size else float("nan")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
