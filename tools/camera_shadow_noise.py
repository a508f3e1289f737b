#!/usr/bin/env python3
"""Seed-to-seed noise of a camera image where only diffraction lights it (issue 11's camera measure).

    python3 tools/camera_shadow_noise.py SCENE.gltf [--spp N] [--ref-spp M] [--modes off,diffracted]
                                         [--reference diffracted] [--fsdiff BIN]
                                         [-- EXTRA RENDER ARGS]

Renders SCENE's camera with --no-diffraction (which pixels are black without
diffraction), once at --ref-spp in the --reference mode (the reference:
which of those pixels diffraction lights), and twice (seeds 1 and 2) at --spp
for each mode in --modes. A mode is a --light-paths mode (off, diffracted,
all), or `connections` (`--connections mis`, no light paths). Over the pixels black without
diffraction and lit in the reference ("bent" pixels) it prints, per mode: the
fraction of them each run left at 0; the relative RMS between the two seeds,
sqrt(mean((a - b)^2)) / mean((a + b) / 2) (each pixel the mean of its R, G,
B); the median per-pixel |a - b| / ((a + b) / 2); and the two runs' mean
against the reference's. The same for the pixels lit without diffraction.
CPU seconds (user + system of the children) per pair of runs.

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


def render(fsdiff, scene, out, spp, seed, extra):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([fsdiff, "render", scene, "--spp", str(spp), "--seed", str(seed), "-o", out,
                    "-q", *extra], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with OpenEXR.File(out) as f:
        # OpenEXR 3 groups R, G, B into one "RGB" channel of shape (h, w, 3).
        img = np.array(f.channels()["RGB"].pixels, dtype=np.float64).mean(axis=-1)
    return img, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def mode_args(mode):
    return ["--connections", "mis"] if mode == "connections" else ["--light-paths", mode]


def noise(a, b, mask):
    a, b = a[mask], b[mask]
    mean = 0.5 * (a + b)
    rel_rms = np.sqrt(np.mean((a - b) ** 2)) / max(np.mean(mean), 1e-300)
    both = mean > 0
    per_pixel = np.median(np.abs(a - b)[both] / mean[both]) if both.any() else float("nan")
    return rel_rms, per_pixel, np.mean(mean)


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--modes", default="off,diffracted")
    ap.add_argument("--reference", default="diffracted")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        plain, _ = render(a.fsdiff, a.scene, os.path.join(tmp, "plain.exr"), 16, 0,
                          ["--no-diffraction", *extra])
        ref, ref_cpu = render(a.fsdiff, a.scene, os.path.join(tmp, "ref.exr"), a.ref_spp, 9,
                              mode_args(a.reference) + extra)
        bent = (plain == 0) & (ref > 0)
        lit = plain > 0
        print("%s: %d pixels, %d black without diffraction, %d of them lit by it in the reference "
              "(%d spp, %.0f CPU s)" % (a.scene, plain.size, (plain == 0).sum(), bent.sum(),
                                        a.ref_spp, ref_cpu))
        print("%-11s %6s %9s %9s %8s %8s %8s | %8s %8s %7s" %
              ("mode", "CPU s", "zero 1", "zero 2", "relRMS", "median", "mean/ref", "lit RMS",
               "lit med", "lit m/r"))
        for mode in a.modes.split(","):
            runs = [render(a.fsdiff, a.scene, os.path.join(tmp, "%s%d.exr" % (mode, s)), a.spp, s,
                           mode_args(mode) + extra) for s in (1, 2)]
            (e1, c1), (e2, c2) = runs
            rms, med, mean = noise(e1, e2, bent)
            lrms, lmed, lmean = noise(e1, e2, lit)
            print("%-11s %6.1f %9.3f %9.3f %8.3f %8.3f %8.3f | %8.3f %8.3f %7.3f" %
                  (mode, c1 + c2, np.mean(e1[bent] == 0), np.mean(e2[bent] == 0), rms, med,
                   mean / max(np.mean(ref[bent]), 1e-300), lrms, lmed,
                   lmean / max(np.mean(ref[lit]), 1e-300)))


if __name__ == "__main__":
    main()
