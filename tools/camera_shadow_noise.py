#!/usr/bin/env python3
"""Seed-to-seed noise of a camera image where only diffraction lights it (issue 11's camera measure).

    python3 tools/camera_shadow_noise.py SCENE.gltf [--spp N] [--ref-spp M] [--plain-spp P]
                                         [--lit-floor F] [--modes off,diffracted]
                                         [--reference diffracted] [--fsdiff BIN[,BIN...]]
                                         [--reference-fsdiff BIN] [--reference-image EXR]
                                         [--seeds A,B[,C,D...]]
                                         [-- EXTRA RENDER ARGS]

Renders SCENE's camera with --no-diffraction at --plain-spp (which pixels
are black without diffraction: enough samples that a pixel straddling a
shadow's border is not taken for black), once at --ref-spp in the
--reference mode with --reference-fsdiff (default: the last of --fsdiff,
the newest; the reference says which of those pixels diffraction lights,
so it must come from the binary that lights the most of them; or read
from --reference-image, rendered before with the same extra arguments),
and twice (seeds 1 and 2, or each pair of --seeds) at --spp for each
mode in --modes and each binary in --fsdiff (one after the other in one run, so that their CPU times
compare). A mode is a --light-paths mode (off, diffracted, all), or
`connections` (`--connections mis`, no light paths). "Bent" pixels: black
without diffraction, and in the reference above --lit-floor times the
median directly lit pixel (default 1e-6, 60 dB below it; 0: any value
above 0). Over them it prints, per mode: the fraction of them each run
left at 0; the relative RMS between the two seeds,
sqrt(mean((a - b)^2)) / mean((a + b) / 2) (each pixel the mean of its R, G,
B), which the image's brightest bent pixels set; the RMS and the median of
the pixels' own relative differences |a - b| / ((a + b) / 2) (over the
pixels that are not 0 in both runs: a pixel 0 in one run counts 2); and the
two runs' mean against the reference's. Over the pixels lit without
diffraction: the relative RMS, the pixels' RMS and the mean against the
reference's. CPU seconds (user + system of the children) per pair of runs.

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
    return load(out), (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def load(path):
    with OpenEXR.File(path) as f:
        # OpenEXR 3 groups R, G, B into one "RGB" channel of shape (h, w, 3).
        return np.array(f.channels()["RGB"].pixels, dtype=np.float64).mean(axis=-1)


def mode_args(mode):
    return ["--connections", "mis"] if mode == "connections" else ["--light-paths", mode]


def noise(a, b, mask):
    a, b = a[mask], b[mask]
    mean = 0.5 * (a + b)
    rel_rms = np.sqrt(np.mean((a - b) ** 2)) / max(np.mean(mean), 1e-300)
    both = mean > 0
    rel = np.abs(a - b)[both] / mean[both]
    if not both.any():
        return rel_rms, float("nan"), float("nan"), np.mean(mean)
    return rel_rms, np.sqrt(np.mean(rel ** 2)), np.median(rel), np.mean(mean)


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
    ap.add_argument("--plain-spp", type=int, default=1024)
    ap.add_argument("--lit-floor", type=float, default=1e-6)
    ap.add_argument("--seeds", default="1,2",
                    help="pairs of seeds A,B[,C,D...]: each pair one row per mode and binary")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    ap.add_argument("--reference-fsdiff", default=None)
    ap.add_argument("--reference-image", default=None,
                    help="an EXR of the reference rendered before (e.g. at 2048 spp, with the "
                    "same extra arguments), instead of rendering one at --ref-spp")
    a = ap.parse_args(argv)
    binaries = a.fsdiff.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        reference_binary = a.reference_fsdiff or binaries[-1]
        plain, _ = render(reference_binary, a.scene, os.path.join(tmp, "plain.exr"), a.plain_spp, 0,
                          ["--no-diffraction", *extra])
        if a.reference_image:
            ref, ref_cpu = load(a.reference_image), 0.0
        else:
            ref, ref_cpu = render(reference_binary, a.scene, os.path.join(tmp, "ref.exr"),
                                  a.ref_spp, 9, mode_args(a.reference) + extra)
        lit = plain > 0
        floor = a.lit_floor * np.median(plain[lit]) if lit.any() else 0.0
        bent = (plain == 0) & (ref > floor)
        print("%s: %d pixels, %d black without diffraction (%d spp), %d of them lit by it in the "
              "reference (%s; above %.3g = %g x the median lit pixel)" %
              (a.scene, plain.size, (plain == 0).sum(), a.plain_spp, bent.sum(),
               a.reference_image or "%d spp, %.0f CPU s" % (a.ref_spp, ref_cpu), floor,
               a.lit_floor))
        print("%-22s %6s %7s %7s %7s %7s %7s %8s | %7s %7s %7s" %
              ("mode", "CPU s", "zero 1", "zero 2", "relRMS", "pix RMS", "pix med", "mean/ref",
               "lit RMS", "lit pix", "lit m/r"))
        seeds = [int(s) for s in a.seeds.split(",")]
        pairs = list(zip(seeds[0::2], seeds[1::2]))
        for mode, pair in ((m, p) for m in a.modes.split(",") for p in pairs):
            for k, binary in enumerate(binaries):
                runs = [render(binary, a.scene, os.path.join(tmp, "%s%d.exr" % (mode, s)), a.spp,
                               s, mode_args(mode) + extra) for s in pair]
                (e1, c1), (e2, c2) = runs
                rms, prms, med, mean = noise(e1, e2, bent)
                lrms, lprms, _, lmean = noise(e1, e2, lit)
                label = mode if len(binaries) == 1 else "%s [%d]" % (mode, k)
                if len(pairs) > 1:
                    label += " %d,%d" % pair
                print("%-22s %6.1f %7.3f %7.3f %7.3f %7.3f %7.3f %8.3f | %7.3f %7.3f %7.3f" %
                      (label, c1 + c2, np.mean(e1[bent] == 0), np.mean(e2[bent] == 0), rms, prms,
                       med, mean / max(np.mean(ref[bent]), 1e-300), lrms, lprms,
                       lmean / max(np.mean(ref[lit]), 1e-300)))


if __name__ == "__main__":
    main()
