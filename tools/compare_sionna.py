#!/usr/bin/env python3
"""fsdiff against Sionna RT on the street canyon, side by side in one run.

    python3 tools/compare_sionna.py [--fsdiff BIN] [--sionna-python PY] [--spp N]
        [--sionna-samples N] [-- EXTRA FSDIFF RENDER ARGS]

Renders scenes/street_canyon.gltf's map with fsdiff (once with
--no-diffraction: which cells are in geometric shadow; then seeds 1 and 2
with the extra arguments) and runs tools/sionna_street_canyon.py (seeds 1
and 2) with the Python of Sionna's venv. In bands of Sionna's path gain
(the mean of its two seeds) over the shadow cells it prints: the cells,
the median and quartiles of fsdiff minus Sionna in dB (path gain
= E lambda^2 / (4 pi) for fsdiff's 1 W isotropic transmitter), the median
seed-to-seed difference of each, and how many cells fsdiff left at 0. It
prints the CPU seconds of each program's two runs (user + system of the
child processes, all threads). Run it on an otherwise idle machine.

Needs numpy and OpenEXR here, and sionna-rt in the venv given (see
tools/sionna_street_canyon.py); neither building nor testing fsdiff needs
them.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile

import numpy as np
import OpenEXR

HERE = os.path.dirname(os.path.abspath(__file__))
LAMBDA = 299792458.0 / 3.5e9
BANDS = ((-100, -80), (-120, -100), (-140, -120), (-160, -140))


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def fsdiff_map(fsdiff, out, spp, seed, extra):
    subprocess.run([fsdiff, "render", os.path.join(HERE, "..", "scenes", "street_canyon.gltf"),
                    "--irradiance-plane", "map", "--spp", str(spp), "--seed", str(seed), "-o", out,
                    "-q", *extra], check=True)
    with OpenEXR.File(out) as f:
        e = np.array(f.channels()["E"].pixels, dtype=np.float64)
    return np.flipud(e) * LAMBDA ** 2 / (4 * np.pi)  # Sionna's row order, path gain


def sionna_map(python, out, samples, seed):
    subprocess.run([python, os.path.join(HERE, "sionna_street_canyon.py"), "--samples",
                    str(samples), "--seed", str(seed), "-o", out], check=True,
                   stdout=subprocess.DEVNULL)
    return np.load(out)


def db(x):
    with np.errstate(divide="ignore"):
        return 10 * np.log10(x)


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument("--fsdiff", default=os.path.join(HERE, "..", "build", "release", "fsdiff"))
    ap.add_argument("--sionna-python", default="/work/sionna/venv/bin/python")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--sionna-samples", type=int, default=10 ** 7)
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    with tempfile.TemporaryDirectory() as tmp:
        shadow = fsdiff_map(a.fsdiff, os.path.join(tmp, "nd.exr"), 4, 0, ["--no-diffraction"]) == 0
        c0 = children_cpu()
        f = [fsdiff_map(a.fsdiff, os.path.join(tmp, "f%d.exr" % s), a.spp, s, extra)
             for s in (1, 2)]
        c1 = children_cpu()
        s = [sionna_map(a.sionna_python, os.path.join(tmp, "s%d.npy" % k), a.sionna_samples, k)
             for k in (1, 2)]
        c2 = children_cpu()
    fm, sm = 0.5 * (f[0] + f[1]), 0.5 * (s[0] + s[1])
    print("street canyon, %d shadow cells; fsdiff %s at %d paths per cell: %.1f CPU s for two "
          "seeds; Sionna %d samples: %.1f CPU s for two seeds (the first compiles its kernels)"
          % (shadow.sum(), " ".join(extra) or "(defaults)", a.spp, c1 - c0, a.sionna_samples,
             c2 - c1))
    for lo, hi in BANDS:
        band = shadow & (sm > 0) & (db(sm) >= lo) & (db(sm) < hi)
        both = band & (fm > 0)
        d = db(fm[both]) - db(sm[both])
        sn = band & (s[0] > 0) & (s[1] > 0)
        fn = both & (f[0] > 0) & (f[1] > 0)
        q = np.percentile(d, [25, 50, 75]) if d.size else [np.nan] * 3
        ns = np.median(np.abs(db(s[0][sn]) - db(s[1][sn]))) if sn.any() else np.nan
        nf = np.median(np.abs(db(f[0][fn]) - db(f[1][fn]))) if fn.any() else np.nan
        # fsdiff's CPU time at Sionna's noise, if noise falls as 1 / sqrt(samples).
        at_sionna = (c1 - c0) * (nf / ns) ** 2 if ns > 0 else np.nan
        print("  Sionna [%4d, %4d) dB: %5d cells; fsdiff - Sionna median %6.1f dB (quartiles "
              "%6.1f, %6.1f); seed to seed: Sionna %4.2f dB, fsdiff %4.2f dB (fsdiff at "
              "Sionna's: ~%.1f CPU s); fsdiff 0 in %d"
              % (lo, hi, band.sum(), q[1], q[0], q[2], ns, nf, at_sionna, (band & (fm == 0)).sum()))
    lit = ~shadow & (sm > 0) & (fm > 0)
    d = db(fm[lit]) - db(sm[lit])
    print("  lit cells: fsdiff - Sionna median %.2f dB (quartiles %.2f, %.2f)"
          % (np.median(d), *np.percentile(d, [25, 75])))


if __name__ == "__main__":
    main()
