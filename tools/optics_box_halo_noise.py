#!/usr/bin/env python3
"""The optics box's halo on the wall: camera against light-traced plane (issue 11's optics measure).

    python3 tools/optics_box_halo_noise.py [--scene scenes/optics_box.gltf] [--camera-spp N]
                                           [--plane-spp M] [--modes diffracted,off] [--fsdiff BIN]

Renders scenes/optics_box.gltf (tools/make_optics_box.py): the camera `wall`
at --max-depth 2 (the wall and one event before it) with --no-diffraction
(which pixels the slit's direct light does not reach), the light-traced
plane `wall` at --max-depth 1 (the same light: the plane counts what
arrives at the wall) twice (seeds 1, 2) at --plane-spp, and the camera
twice per --light-paths mode at --camera-spp.
The camera images exactly the plane's 1 m x 1 m of the back wall, pixel for
cell, so the wall's radiance is L = (0.8 / pi) E (Lambert, albedo 0.8).

Halo pixels: black without diffraction and lit on the plane in a third run
(seed 3; a mask from the compared runs would favour their upward noise). For each estimator it prints the CPU seconds per run (user + system of
the children), the relative RMS between its two seeds over the halo,
r = sqrt(mean((a - b)^2)) / mean((a + b) / 2), the per-run relative noise
r / sqrt(2), the CPU seconds extrapolated to 10 % per pixel (the run's time
times (r / sqrt(2) / 0.1)^2, noise falling as 1 / sqrt(time)), and the halo's
mean against the plane's (as radiance), with its standard error from the two
seeds' difference.

Needs numpy and the OpenEXR Python package (`pip install numpy OpenEXR`, in a
venv of its own); neither building nor testing fsdiff needs them.
"""
import argparse
import math
import os
import resource
import subprocess
import tempfile

import numpy as np
import OpenEXR

ALBEDO = 0.8  # the back wall's (tools/make_optics_box.py)


def render(fsdiff, scene, out, spp, seed, extra, depth=2):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([fsdiff, "render", scene, "--spp", str(spp), "--seed", str(seed), "-o", out,
                    "--max-depth", str(depth), "-q", *extra], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with OpenEXR.File(out) as f:
        ch = f.channels()
        # OpenEXR 3 groups R, G, B into one "RGB" channel of shape (h, w, 3).
        px = np.array(ch["E"].pixels if "E" in ch else ch["RGB"].pixels, dtype=np.float64)
        img = px.mean(axis=-1) if px.ndim == 3 else px
    return img, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def report(name, runs, halo, plane_mean):
    (a, ca), (b, cb) = runs
    x, y = a[halo], b[halo]
    mean = 0.5 * (x + y)
    r = np.sqrt(np.mean((x - y) ** 2)) / np.mean(mean)
    cpu = 0.5 * (ca + cb)
    per_run = r / math.sqrt(2.0)
    t10 = cpu * (per_run / 0.1) ** 2
    # Standard error of the halo's mean over both runs, pixels taken as
    # independent: each pixel's variance is estimated by (a - b)^2 / 2, and
    # the mean of the two runs has half of it.
    err = math.sqrt(np.sum((x - y) ** 2 / 4.0)) / x.size
    print("%-22s %8.1f %8.3f %8.3f %10.3g %8.3f +- %.3f" %
          (name, cpu, r, per_run, t10, np.mean(mean) / plane_mean, err / plane_mean))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=os.path.join(here, "..", "scenes", "optics_box.gltf"))
    ap.add_argument("--camera-spp", type=int, default=64)
    ap.add_argument("--plane-spp", type=int, default=64)
    ap.add_argument("--modes", default="diffracted,off")
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        plain, _ = render(a.fsdiff, a.scene, os.path.join(tmp, "plain.exr"), 4, 0,
                          ["--no-diffraction"])
        # One scattering event fewer: the camera's count includes the wall's.
        plane = [render(a.fsdiff, a.scene, os.path.join(tmp, "plane%d.exr" % s), a.plane_spp, s,
                        ["--irradiance-plane", "wall"], depth=1) for s in (1, 2)]
        to_radiance = ALBEDO / math.pi
        plane = [(e * to_radiance, c) for e, c in plane]
        # The mask from a third, independent run: chosen by the compared
        # runs' own values it would favour their upward fluctuations.
        mask_run, _ = render(a.fsdiff, a.scene, os.path.join(tmp, "mask.exr"), a.plane_spp, 3,
                             ["--irradiance-plane", "wall"], depth=1)
        halo = (plain == 0) & (mask_run > 0)
        plane_mean = 0.5 * (np.mean(plane[0][0][halo]) + np.mean(plane[1][0][halo]))
        print("%s: %d pixels, %d in the halo (black without diffraction, lit on the plane)" %
              (a.scene, plain.size, halo.sum()))
        print("%-22s %8s %8s %8s %10s %s" % ("estimator", "CPU s", "r", "r/sqrt2", "CPU s @10%",
                                             "halo mean / plane's"))
        report("plane, %d spp" % a.plane_spp, plane, halo, plane_mean)
        for mode in a.modes.split(","):
            runs = [render(a.fsdiff, a.scene, os.path.join(tmp, "%s%d.exr" % (mode, s)),
                           a.camera_spp, s, ["--light-paths", mode]) for s in (1, 2)]
            report("camera %s, %d spp" % (mode, a.camera_spp), runs, halo, plane_mean)


if __name__ == "__main__":
    main()
