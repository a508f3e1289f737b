#!/usr/bin/env python3
"""Sionna RT's radio map of the street canyon, for side-by-side runs with fsdiff.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
        python3 tools/sionna_street_canyon.py --samples N --seed S -o OUT.npy

Sionna RT's own `simple_street_canyon` scene at 3.5 GHz, one isotropic
transmitter where scenes/street_canyon.gltf has it (Sionna coordinates
0.44, 0.48, 10.0: tools/make_street_canyon.py), an isotropic receiver map of
180 x 120 cells of 1 m at 1.5 m height, line of sight and first-order
diffraction only (no reflection, no refraction: the like-for-like set-up of
fsdiff's black, diffracting walls). Writes the path gain (rows south to
north, as Sionna orders them) to OUT.npy and prints the process CPU seconds
and the wall seconds of the solver call.

Needs `pip install sionna-rt numpy` in a venv of its own and Debian's
libllvm19; neither building nor testing fsdiff needs them.
"""
import argparse
import time

import numpy as np
import sionna.rt as rt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=10**6, help="samples per transmitter")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--out", required=True)
    a = ap.parse_args()
    scene = rt.load_scene(rt.scene.simple_street_canyon)
    scene.frequency = 3.5e9
    scene.tx_array = rt.PlanarArray(num_rows=1, num_cols=1, vertical_spacing=0.5,
                                    horizontal_spacing=0.5, pattern="iso", polarization="V")
    scene.rx_array = scene.tx_array
    scene.add(rt.Transmitter("tx", position=[0.44, 0.48, 10.0]))
    solver = rt.RadioMapSolver()
    kwargs = dict(center=[0.0, 0.0, 1.5], orientation=[0.0, 0.0, 0.0], size=[180.0, 120.0],
                  cell_size=[1.0, 1.0], max_depth=1, los=True, specular_reflection=False,
                  diffuse_reflection=False, refraction=False, diffraction=True)
    solver(scene, samples_per_tx=1000, seed=0, **kwargs)  # compiles the kernels
    c0, w0 = time.process_time(), time.perf_counter()
    rm = solver(scene, samples_per_tx=a.samples, seed=a.seed, **kwargs)
    pg = np.array(rm.path_gain)[0]
    c1, w1 = time.process_time(), time.perf_counter()
    np.save(a.out, pg)
    print("sionna: %d samples, seed %d: %.1f CPU s, %.1f s wall" % (a.samples, a.seed, c1 - c0,
                                                                    w1 - w0))


if __name__ == "__main__":
    main()
