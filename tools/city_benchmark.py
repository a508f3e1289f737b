#!/usr/bin/env python3
"""Issue 12's measures on the procedural city, diffraction on against off.

    python3 tools/city_benchmark.py [--scene scenes/city.gltf] [--spp 16] [--seeds 1,2]
                                    [--fsdiff BIN[,BIN...]] [-- EXTRA RENDER ARGS]

Renders the scene's camera (its defaults: 250 x 167, max depth 6) with each
binary, without and with diffraction, once per seed, one render after the
other in one run (so that their CPU times compare), each with --stats. Prints
per binary:
  * CPU seconds (user + system of the render process) and wall seconds
    without and with diffraction, and the CPU ratio (issue 12: at most 10);
  * with diffraction: lobes built, mean edge pieces per lobe, the thread CPU
    microseconds per footprint query and per construction, the share of the
    lobe phases (query, construction, eval and sampling) in the render's CPU
    time, and the share of diffracted paths that ended for want of an exit
    point (`no_exit_point` over `diffracted_paths + no_exit_point`);
  * lit pixels (non-zero without diffraction in every seed): the RMS of the
    pixels' relative differences |a - b| / ((a + b) / 2) between the first
    two seeds, without and with diffraction, and their ratio (issue 12: at
    most 1.5; a pixel 0 in either seed counts 2), and the share of those
    pixels that diffraction leaves at 0 in either seed.

Needs numpy and the OpenEXR Python package (`pip install numpy OpenEXR`, in a
venv of its own); neither building nor testing fsdiff needs them.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import OpenEXR


def render(fsdiff, scene, out, seed, args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall0 = time.monotonic()
    stats = out + ".json"
    subprocess.run([fsdiff, "render", scene, "--seed", str(seed), "-o", out, "--stats", stats,
                    "-q", *args], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    st_wall = time.monotonic() - wall0
    with OpenEXR.File(out) as f:
        img = np.array(f.channels()["RGB"].pixels, dtype=np.float64).mean(axis=-1)
    with open(stats) as f:
        st = json.load(f)
    st["wall_seconds"] = st_wall
    return img, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), st


def pixel_rms(a, b, mask):
    """RMS of |a - b| / ((a + b) / 2) over `mask`; a pixel 0 in both counts 2
    (it should be lit), as one 0 in one of them does."""
    m = (a + b) / 2
    rel = np.where(m > 0, np.abs(a - b) / np.where(m > 0, m, 1.0), 2.0)
    return float(np.sqrt(np.mean(rel[mask] ** 2)))


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=os.path.join(here, "..", "scenes", "city.gltf"))
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--fsdiff", default=os.path.join(here, "..", "build", "release", "fsdiff"))
    a = ap.parse_args(argv)
    seeds = [int(s) for s in a.seeds.split(",")]
    if len(seeds) < 2:
        ap.error("--seeds needs at least two seeds")
    common = ["--spp", str(a.spp), *extra]
    with tempfile.TemporaryDirectory() as tmp:
        for k, binary in enumerate(a.fsdiff.split(",")):
            runs = {}
            for mode, args in (("off", ["--no-diffraction"]), ("on", [])):
                runs[mode] = [render(binary, a.scene, os.path.join(tmp, "%d_%s_%d.exr" % (k, mode, s)),
                                     s, common + args) for s in seeds]
            off_cpu = sum(r[1] for r in runs["off"]) / len(seeds)
            on_cpu = sum(r[1] for r in runs["on"]) / len(seeds)
            print("[%d] %s: %s, %d spp, seeds %s" % (k, binary, a.scene, a.spp, a.seeds))
            off_wall = sum(r[2]["wall_seconds"] for r in runs["off"]) / len(seeds)
            on_wall = sum(r[2]["wall_seconds"] for r in runs["on"]) / len(seeds)
            print("  per render: without diffraction %.1f CPU s (%.1f s wall), with %.1f CPU s "
                  "(%.1f s wall): %.1f x CPU" % (off_cpu, off_wall, on_cpu, on_wall, on_cpu / off_cpu))
            lobes = [r[2]["lobes"] for r in runs["on"]]
            times = [r[2]["lobe_seconds"] for r in runs["on"]]
            built = sum(l["built"] for l in lobes)
            queries = sum(l["footprint_queries"] for l in lobes)
            edges = sum(l["mean_edges"] * l["built"] for l in lobes) / max(built, 1)
            q = sum(t["footprint_query"] for t in times)
            c = sum(t["construction"] for t in times)
            e = sum(t["eval_and_sample"] for t in times)
            total = on_cpu * len(seeds)
            lost = sum(l["no_exit_point"] for l in lobes)
            went = sum(l["diffracted_paths"] for l in lobes) + lost
            print("  lobes %d per render, %.0f edge pieces each; %.0f us per query, %.0f us per "
                  "construction; of the CPU time: query %.0f %%, construction %.0f %%, eval and "
                  "sampling %.0f %%" % (built / len(seeds), edges, 1e6 * q / max(queries, 1),
                                       1e6 * c / max(built, 1), 100 * q / total, 100 * c / total,
                                       100 * e / total))
            print("  paths through a lobe that ended for want of an exit point: %.1f %% (%d of %d)" %
                  (100.0 * lost / max(went, 1), lost, went))
            lit = np.all([r[0] > 0 for r in runs["off"]], axis=0)
            (a0, _, _), (a1, _, _) = runs["off"][:2]
            (b0, _, _), (b1, _, _) = runs["on"][:2]
            off_rms, on_rms = pixel_rms(a0, a1, lit), pixel_rms(b0, b1, lit)
            print("  lit pixels (%d): pixel RMS between seeds without diffraction %.3f, with %.3f: "
                  "%.2f x; left at 0 with diffraction %.1f %%" %
                  (lit.sum(), off_rms, on_rms, on_rms / off_rms,
                   100.0 * np.mean((b0[lit] == 0) | (b1[lit] == 0))))


if __name__ == "__main__":
    main()
