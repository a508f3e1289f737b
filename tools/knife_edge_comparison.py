#!/usr/bin/env python3
"""Compare fsdiff behind one straight edge with the ITU-R P.526 knife-edge loss.

    python3 tools/knife_edge_comparison.py               # the full run (~2 min on 2 cores)
    python3 tools/knife_edge_comparison.py --quick       # 1/20 of the samples, ~15 s, noisy
    python3 tools/knife_edge_comparison.py --fsdiff build/release/fsdiff --workdir /tmp/ke

Set-up (docs/KNIFE_EDGE.md): a point transmitter (1 W/sr) at (0, 20, -100) m
lights a thin, very wide, black screen, a closed box x in [-300, 300],
y in [0, 20], z in [-0.05, 0.05] m whose material diffracts, in free space,
at 3.5 GHz.  Each receiver is an irradiance plane of one row of 8 cells of
0.1 m x 0.1 m (independent estimates: the standard error comes from their
spread), scalar irradiance (an isotropic antenna), at x = 0 (|x| <= 0.4 m),
z = +100 m, facing the screen, at the heights where the knife-edge parameter

    nu = h sqrt(2 (d1 + d2) / (lambda d1 d2))

takes the values -1, -0.75, ..., 3 (h: height of the edge above the
straight transmitter-receiver line).  For each receiver the script prints,
as Markdown:

    fsdiff loss  L = -10 log10(E / E_free), E_free = I / r^2, of the mean
                 over the 8 cells, with its standard error,
    ITU-R P.526  J(nu) = 6.9 + 20 log10(sqrt((nu - 0.1)^2 + 1) + nu - 0.1) dB
                 (nu > -0.78; taken as 0 below),
    exact        -20 log10 |F(nu)|, F(nu) = ((1 + j)/2) int_nu^inf
                 exp(-j pi t^2 / 2) dt: the Fresnel-Kirchhoff half-plane
                 (Fresnel integrals by Simpson quadrature), and the same for
                 the real 20 m tall strip (its bottom edge too, coherently),
    differences  fsdiff - ITU and fsdiff - exact half-plane, dB,

and, clearly labelled: the same solid as one 8-vertex box (the natural
mesh; as fast to render since faces are no longer subdivided, see
docs/KNIFE_EDGE.md) at a few nu,
a sensitivity run with --sigma-wavelengths 10, and --no-diffraction (the
shadow must be exactly empty).  The main renders use the same solid cut
into 30 columns of 20 m (124 welded vertices, closed, outward-facing):
the same geometry, but no 600 m x 20 m sliver triangles.

The models differ (docs/KNIFE_EDGE.md), so nothing here passes or fails.
Python 3 standard library only; the EXR files are read by a small reader
below (single-part scanline, FLOAT/HALF, NONE/ZIPS/ZIP compression).
Renders run as parallel single-threaded fsdiff processes (one per core);
fsdiff gives the same image for a seed on any --threads.
"""

from __future__ import annotations

import argparse
import base64
import concurrent.futures
import json
import math
import os
import platform
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

C_LIGHT = 299_792_458.0        # m/s
FREQUENCY = 3.5e9              # Hz
WAVELENGTH = C_LIGHT / FREQUENCY
INTENSITY = 1.0                # W/sr, the point transmitter
D1 = 100.0                     # transmitter to screen, m
D2 = 100.0                     # screen to receivers, m
EDGE_Y = 20.0                  # top edge of the screen, m
BOTTOM_Y = 0.0                 # bottom edge, m
TX_Y = 20.0                    # transmitter height, m
SCREEN_X = 300.0               # screen half-width, m
SCREEN_HALF_Z = 0.05           # screen half-thickness, m
COLUMN_WIDTH = 20.0            # the tiled mesh: columns of this width, m
CELL = 0.1                     # receiver cell, m x m
CELLS = 8                      # cells per receiver, side by side along x: independent estimates
NUS = [-1.0 + 0.25 * i for i in range(17)]          # -1 ... 3
BOX_CHECK_NUS = [0.5, 1.0, 2.0, 3.0]


def spp_factor(nu: float) -> float:
    """Samples where the noise is: the lit side converges fast (the direct
    wave dominates); just inside the shadow the lobe's narrow forward peak
    makes the estimate heavy-tailed."""
    if nu < 0.0:
        return 0.25
    return 2.0 if nu <= 1.25 else 1.0

ROOT = Path(__file__).resolve().parent.parent


# --------------------------------------------------------------------------
# geometry of the set-up

def nu_scale() -> float:
    """nu per metre of clearance h: sqrt(2 (d1 + d2) / (lambda d1 d2))."""
    return math.sqrt(2.0 * (D1 + D2) / (WAVELENGTH * D1 * D2))


def line_height_at_screen(y_r: float) -> float:
    """Height at z = 0 of the straight line from the transmitter
    (0, TX_Y, -D1) to the receiver (0, y_r, +D2)."""
    return TX_Y + (y_r - TX_Y) * D1 / (D1 + D2)


def nu_of(y_r: float) -> float:
    return (EDGE_Y - line_height_at_screen(y_r)) * nu_scale()


def nu_bottom(y_r: float) -> float:
    """nu of the bottom edge (negative: it lies below the line)."""
    return (BOTTOM_Y - line_height_at_screen(y_r)) * nu_scale()


def receiver_height(nu: float) -> float:
    """The inverse of nu_of: the line must pass h = nu / nu_scale below the edge."""
    line_y = EDGE_Y - nu / nu_scale()
    return TX_Y + (line_y - TX_Y) * (D1 + D2) / D1


def free_space_irradiance(y_r: float) -> float:
    """E_free = I / r^2, r the transmitter-receiver distance."""
    return INTENSITY / ((y_r - TX_Y) ** 2 + (D1 + D2) ** 2)


def plane_name(i: int) -> str:
    return f"rx{i:02d}"


# --------------------------------------------------------------------------
# meshes: closed, outward-facing (counter-clockwise seen from outside), welded

def box_columns(xs):
    """The box [xs[0], xs[-1]] x [BOTTOM_Y, EDGE_Y] x [-hz, hz], cut into
    columns at the x values xs (no faces between columns)."""
    y0, y1, z0, z1 = BOTTOM_Y, EDGE_Y, -SCREEN_HALF_Z, SCREEN_HALF_Z
    ids, pos, idx = {}, [], []

    def vid(p):
        if p not in ids:
            ids[p] = len(pos)
            pos.append(p)
        return ids[p]

    n = len(xs) - 1
    for i in range(n):
        x0, x1 = xs[i], xs[i + 1]
        c = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
             (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
        quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2)]   # -z +z -y +y
        if i == 0:
            quads.append((0, 4, 7, 3))                                      # -x
        if i == n - 1:
            quads.append((1, 2, 6, 5))                                      # +x
        for a, b, cc, d in quads:
            va, vb, vc, vd = (vid(c[q]) for q in (a, b, cc, d))
            idx += [va, vb, vc, va, vc, vd]
    check_closed(pos, idx)
    return pos, idx


def check_closed(pos, idx):
    """Every directed edge once and its reverse once; positive volume."""
    directed = {}
    for t in range(0, len(idx), 3):
        for k in range(3):
            e = (idx[t + k], idx[t + (k + 1) % 3])
            directed[e] = directed.get(e, 0) + 1
    assert all(v == 1 and directed.get((e[1], e[0])) == 1 for e, v in directed.items()), \
        "mesh not closed or inconsistently wound"
    vol = 0.0
    for t in range(0, len(idx), 3):
        a, b, c = (pos[idx[t + k]] for k in range(3))
        vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
    expect = 2 * SCREEN_X * (EDGE_Y - BOTTOM_Y) * 2 * SCREEN_HALF_Z
    assert abs(vol - expect) < 1e-6 * expect, ("volume", vol, expect)


def box8():
    return box_columns([-SCREEN_X, SCREEN_X])


def box_tiled():
    n = int(round(2 * SCREEN_X / COLUMN_WIDTH))
    return box_columns([-SCREEN_X + i * COLUMN_WIDTH for i in range(n + 1)])


# --------------------------------------------------------------------------
# glTF writer (one embedded buffer, float32 positions, uint16 indices)

def receiver_planes():
    """One plane per nu: CELLS cells of CELL x CELL side by side along x (|x| <= 0.4 m,
    where nothing depends on x: the edge is 600 m long), facing the screen."""
    return [{"name": plane_name(i), "center": [0.0, receiver_height(nu), D2],
             "normal": [0.0, 0.0, -1.0], "up": [0.0, 1.0, 0.0],
             "size": [CELLS * CELL, CELL], "cells": [CELLS, 1], "hemisphere": False}
            for i, nu in enumerate(NUS)]


def write_scene(path: Path, mesh) -> None:
    pos, idx = mesh
    assert len(pos) < 65536
    vbytes = b"".join(struct.pack("<3f", *p) for p in pos)
    ibytes = b"".join(struct.pack("<H", i) for i in idx)
    blob = vbytes + ibytes
    gltf = {
        "asset": {"version": "2.0", "generator": "fsdiff tools/knife_edge_comparison.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "transmitter", "type": "point", "color": [1.0, 1.0, 1.0],
             "intensity": INTENSITY}]}},
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64,"
                            + base64.b64encode(blob).decode("ascii")}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(vbytes), "target": 34962},
            {"buffer": 0, "byteOffset": len(vbytes), "byteLength": len(ibytes), "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": [min(p[i] for p in pos) for i in range(3)],
             "max": [max(p[i] for p in pos) for i in range(3)]},
            {"bufferView": 1, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
        # black: no reflection, only the direct wave and diffraction
        "materials": [{"name": "black_screen",
                       "pbrMetallicRoughness": {"baseColorFactor": [0.0, 0.0, 0.0, 1.0],
                                                "metallicFactor": 0.0, "roughnessFactor": 1.0},
                       "extras": {"fsdiff": {"diffraction": True}}}],
        "meshes": [{"name": "screen", "primitives": [
            {"attributes": {"POSITION": 0}, "indices": 1, "material": 0, "mode": 4}]}],
        "nodes": [{"name": "screen", "mesh": 0},
                  {"name": "transmitter", "translation": [0.0, TX_Y, -D1],
                   "extensions": {"KHR_lights_punctual": {"light": 0}}}],
        "scenes": [{"name": "knife_edge", "nodes": [0, 1], "extras": {"fsdiff": {
            "frequency": FREQUENCY, "light_units": "radiometric",
            "irradiance_planes": receiver_planes()}}}],
        "scene": 0,
    }
    path.write_text(json.dumps(gltf, indent=1, sort_keys=True) + "\n")


# --------------------------------------------------------------------------
# a minimal OpenEXR reader

def _undo_zip(raw: bytes) -> bytes:
    t = bytearray(raw)
    for i in range(1, len(t)):                       # undo the predictor
        t[i] = (t[i - 1] + t[i] - 128) & 0xFF
    half = (len(t) + 1) // 2                         # de-interleave
    out = bytearray(len(t))
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return bytes(out)


def read_exr(path: Path):
    """Returns (width, height, {channel: [row-major floats]})."""
    data = path.read_bytes()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ValueError(f"{path}: not an OpenEXR file")
    flags = struct.unpack_from("<I", data, 4)[0]
    if flags & (0x200 | 0x800 | 0x1000):
        raise ValueError(f"{path}: tiled, deep or multi-part EXR not supported")
    p, attrs = 8, {}
    while data[p] != 0:
        e = data.index(b"\0", p)
        name = data[p:e].decode()
        e2 = data.index(b"\0", e + 1)
        size = struct.unpack_from("<i", data, e2 + 1)[0]
        attrs[name] = data[e2 + 5:e2 + 5 + size]
        p = e2 + 5 + size
    p += 1
    chl, q, chans = attrs["channels"], 0, []
    while chl[q] != 0:
        e = chl.index(b"\0", q)
        ptype, _, xs, ys = struct.unpack_from("<iB3xii", chl, e + 1)
        if (xs, ys) != (1, 1) or ptype not in (1, 2):
            raise ValueError(f"{path}: only unsampled HALF/FLOAT channels are supported")
        chans.append((chl[q:e].decode(), ptype))
        q = e + 17
    xmin, ymin, xmax, ymax = struct.unpack("<4i", attrs["dataWindow"])
    width, height = xmax - xmin + 1, ymax - ymin + 1
    comp = attrs["compression"][0]
    lines_per_block = {0: 1, 2: 1, 3: 16}.get(comp)
    if lines_per_block is None:
        raise ValueError(f"{path}: EXR compression {comp} not supported")
    nblocks = (height + lines_per_block - 1) // lines_per_block
    offsets = struct.unpack_from(f"<{nblocks}Q", data, p)
    size_of = {1: 2, 2: 4}
    line_bytes = sum(size_of[t] for _, t in chans) * width
    out = {name: [0.0] * (width * height) for name, _ in chans}
    for off in offsets:
        y, size = struct.unpack_from("<ii", data, off)
        block = data[off + 8:off + 8 + size]
        nlines = min(lines_per_block, ymax - y + 1)
        expected = line_bytes * nlines
        if comp != 0 and size < expected:            # else stored raw
            block = _undo_zip(zlib.decompress(block))
        if len(block) != expected:
            raise ValueError(f"{path}: bad block at y = {y}")
        b = 0
        for line in range(nlines):
            row = y - ymin + line
            for name, t in chans:
                fmt = f"<{width}{'f' if t == 2 else 'e'}"
                out[name][row * width:(row + 1) * width] = struct.unpack_from(fmt, block, b)
                b += size_of[t] * width
    return width, height, out


# --------------------------------------------------------------------------
# knife-edge references

def itu_j(nu: float):
    """ITU-R P.526 single knife-edge approximation; None for nu <= -0.78."""
    if nu <= -0.78:
        return None
    return 6.9 + 20.0 * math.log10(math.sqrt((nu - 0.1) ** 2 + 1.0) + nu - 0.1)


def fresnel_cs(x: float):
    """C(x), S(x) = int_0^x cos, sin(pi t^2 / 2) dt by composite Simpson,
    with enough intervals that the phase moves < 0.02 rad per interval."""
    if x == 0.0:
        return 0.0, 0.0
    n = 2 * max(1000, int(math.ceil(abs(x) * math.pi * abs(x) / 0.04)))
    h = x / n
    sc = ss = 0.0
    for i in range(n + 1):
        t = i * h
        w = 1.0 if i in (0, n) else (4.0 if i % 2 else 2.0)
        a = math.pi * t * t / 2.0
        sc += w * math.cos(a)
        ss += w * math.sin(a)
    return sc * h / 3.0, ss * h / 3.0


def fresnel_f(nu: float) -> complex:
    """F(nu) = ((1 + j)/2) int_nu^inf exp(-j pi t^2/2) dt
    = ((1 + j)/2) [(1/2 - C(nu)) - j (1/2 - S(nu))]; |F(-inf)| = 1, F(0) = 1/2."""
    c, s = fresnel_cs(nu)
    return (1 + 1j) / 2 * complex(0.5 - c, -(0.5 - s))


def loss_of_field(f: complex) -> float:
    return -20.0 * math.log10(abs(f))


def half_plane_loss(nu: float) -> float:
    return loss_of_field(fresnel_f(nu))


def strip_loss(nu_top: float, nu_bot: float) -> float:
    """The screen as it is: open above the top edge (t > nu_top) and below the
    bottom edge (t < nu_bot < nu_top); F = F(nu_top) + F(-nu_bot).  The side
    edges at x = +-300 m (|nu| ~ 205) are left out."""
    return loss_of_field(fresnel_f(nu_top) + fresnel_f(-nu_bot))


# --------------------------------------------------------------------------
# rendering

class Runner:
    """Runs fsdiff renders as parallel single-threaded processes."""

    def __init__(self, fsdiff: str, work: Path, workers: int):
        self.fsdiff, self.work, self.workers = fsdiff, work, workers
        self.jobs = []

    def add(self, key, scene: Path, plane: str, spp: int, seed: int, extra=()):
        out = self.work / f"{'_'.join(str(k) for k in key)}.exr"
        cmd = [self.fsdiff, "render", str(scene), "--irradiance-plane", plane, "-o", str(out),
               "--spp", str(spp), "--max-depth", "2", "--seed", str(seed), "--threads", "1",
               "-q", *extra]
        self.jobs.append((key, cmd, out, spp))

    def run(self, log):
        results, times = {}, {}

        def one(job):
            key, cmd, out, _ = job
            t0 = time.monotonic()
            res = subprocess.run(cmd, capture_output=True, text=True)
            dt = time.monotonic() - t0
            if res.returncode != 0:
                raise RuntimeError(f"fsdiff exited {res.returncode}: {' '.join(cmd)}\n"
                                   f"{res.stderr.strip()}")
            w, h, chans = read_exr(out)
            assert (w, h) == (CELLS, 1) and "E" in chans, (w, h, list(chans))
            out.unlink()
            return key, list(chans["E"]), dt

        # the longest first, so that the pool ends together
        jobs = sorted(self.jobs, key=lambda j: -j[3] * (20 if "box" in j[0][0] else 1))
        total = sum(j[3] for j in jobs)
        done, shown = 0, -1
        t0 = time.monotonic()
        with concurrent.futures.ThreadPoolExecutor(self.workers) as pool:
            spp_of = {j[0]: j[3] for j in jobs}
            futures = [pool.submit(one, j) for j in jobs]
            try:
                for fut in concurrent.futures.as_completed(futures):
                    key, e, dt = fut.result()
                    results[key], times[key] = e, dt
                    done += spp_of[key]
                    if int(done / total * 10) > shown:
                        shown = int(done / total * 10)
                        log(f"  {done / total * 100:5.1f} % of the samples, "
                            f"{time.monotonic() - t0:5.0f} s")
            except BaseException:
                for fut in futures:          # do not start the rest
                    fut.cancel()
                raise
        self.jobs = []
        return results, times


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, math.nan
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, sd / math.sqrt(n)


def db_loss(e_ratio: float) -> float:
    return -10.0 * math.log10(e_ratio) if e_ratio > 0.0 else math.inf


def db_err(m: float, se: float) -> float:
    """Half-width in dB of mean +- SE, the larger side: 10 log10(m / (m - se))."""
    if not (m > 0.0) or math.isnan(se):
        return math.nan
    return 10.0 * math.log10(m / (m - se)) if se < m else math.inf


def fmt(x, d=2):
    if x is None:
        return "—"
    if isinstance(x, float) and math.isinf(x):
        return "∞"
    if isinstance(x, float) and math.isnan(x):
        return "?"
    return f"{x:.{d}f}"


def fmt_loss(m_ratio: float, se_ratio: float) -> str:
    return f"{fmt(db_loss(m_ratio))} ± {fmt(db_err(m_ratio, se_ratio), 1)}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fsdiff", default=str(ROOT / "build" / "dev" / "fsdiff"),
                    help="the fsdiff binary (default build/dev/fsdiff; copied first, so that a "
                         "rebuild during the run changes nothing)")
    ap.add_argument("--spp", type=int, default=1_000_000,
                    help=f"main renders: samples per cell ({CELLS} cells per receiver; default 1e6)")
    ap.add_argument("--box-spp", type=int, default=150_000,
                    help="8-vertex-box check: samples per cell (default 1.5e5; 0 skips it)")
    ap.add_argument("--sigma-check", type=float, default=10.0,
                    help="sensitivity run at this --sigma-wavelengths (default 10; 0 skips it)")
    ap.add_argument("--sigma-spp", type=int, default=400_000,
                    help="sensitivity run: samples per cell (default 4e5)")
    ap.add_argument("--quick", action="store_true",
                    help="a smoke run with 1/20 of the samples (a minute or two)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="parallel single-threaded renders (default: the number of cores)")
    ap.add_argument("--workdir", default=None,
                    help="keep the scenes and results.json here (default: a temporary directory)")
    args = ap.parse_args(argv)
    if args.quick:
        args.spp, args.box_spp, args.sigma_spp = (max(1, v // 20) for v in
                                                   (args.spp, args.box_spp, args.sigma_spp))
    if not os.access(args.fsdiff, os.X_OK):
        ap.error(f"{args.fsdiff}: not an executable (build it: cmake --build build/dev -j2)")
    log = lambda msg: print(msg, file=sys.stderr, flush=True)

    t_start = time.monotonic()
    tmp = None
    if args.workdir:
        work = Path(args.workdir)
        work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="knife_edge_")
        work = Path(tmp.name)
    fsdiff = str(work / "fsdiff")
    shutil.copy2(args.fsdiff, fsdiff)
    version = subprocess.run([fsdiff, "--version"], capture_output=True, text=True).stdout.strip()
    tiled_scene, box_scene = work / "knife_edge_tiled.gltf", work / "knife_edge_box8.gltf"
    tiled_mesh, box_mesh = box_tiled(), box8()
    write_scene(tiled_scene, tiled_mesh)
    write_scene(box_scene, box_mesh)

    ys = [receiver_height(nu) for nu in NUS]
    for nu, y in zip(NUS, ys):
        assert abs(nu_of(y) - nu) < 1e-9
    e_free = [free_space_irradiance(y) for y in ys]
    log(f"{version}; lambda = {WAVELENGTH:.6f} m, nu = {nu_scale():.5f} m^-1 x h, "
        f"{len(NUS)} receivers x {CELLS} cells, {args.workers} parallel renders")

    run = Runner(fsdiff, work, args.workers)
    main_spp = [max(1, int(args.spp * spp_factor(nu))) for nu in NUS]
    box_idx = [i for i, nu in enumerate(NUS) if nu in BOX_CHECK_NUS]
    for i in range(len(NUS)):
        # a seed of its own for every render: the receivers' noise is independent
        run.add(("main", i), tiled_scene, plane_name(i), main_spp[i], 1000 + i)
        run.add(("off", i), tiled_scene, plane_name(i), 4096, 1, ["--no-diffraction"])
    if args.box_spp > 0:
        for i in box_idx:
            run.add(("box", i), box_scene, plane_name(i), args.box_spp, 2000 + i)
            run.add(("boxoff", i), box_scene, plane_name(i), 4096, 1, ["--no-diffraction"])
    if args.sigma_check > 0:
        for i in range(len(NUS)):
            run.add(("sigma", i), tiled_scene, plane_name(i), args.sigma_spp, 3000 + i,
                    ["--sigma-wavelengths", f"{args.sigma_check:g}"])
    log(f"{len(run.jobs)} renders, {sum(j[3] for j in run.jobs) * CELLS / 1e6:.0f} M samples")
    try:
        res, times = run.run(log)
    except RuntimeError as e:
        log(f"knife_edge_comparison: {e}")
        return 1

    def group_time(kind):
        return sum(t for k, t in times.items() if k[0] == kind)

    def group_samples(kind):
        return sum(spp for k, spp in run_spp.items() if k[0] == kind) * CELLS

    run_spp = {("main", i): main_spp[i] for i in range(len(NUS))}
    run_spp.update({("box", i): args.box_spp for i in box_idx} if args.box_spp > 0 else {})
    run_spp.update({("sigma", i): args.sigma_spp for i in range(len(NUS))}
                   if args.sigma_check > 0 else {})

    def ratios(kind, i):
        return [e / e_free[i] for e in res[(kind, i)]]

    rows = []
    for i, nu in enumerate(NUS):
        y = ys[i]
        m, se = mean_se(ratios("main", i))
        j = itu_j(nu)
        ex = half_plane_loss(nu)
        row = {"nu": nu, "y_r": y, "nu_bottom": nu_bottom(y), "E_free": e_free[i],
               "fsdiff_ratio": m, "fsdiff_ratio_se": se, "fsdiff_db": db_loss(m),
               "fsdiff_db_err": db_err(m, se), "samples_per_cell": main_spp[i],
               "fsdiff_cell_db": [db_loss(r) for r in ratios("main", i)],
               "itu_db": j, "exact_half_plane_db": ex,
               "exact_strip_db": strip_loss(nu, nu_bottom(y)),
               "minus_itu_db": db_loss(m) - (0.0 if j is None else j),
               "minus_exact_db": db_loss(m) - ex,
               "no_diffraction_ratio": mean_se(ratios("off", i))[0]}
        if ("box", i) in res:
            bm, bse = mean_se(ratios("box", i))
            row.update(box_ratio=bm, box_ratio_se=bse,
                       box_cell_db=[db_loss(r) for r in ratios("box", i)],
                       box_no_diffraction_ratio=mean_se(ratios("boxoff", i))[0])
        if ("sigma", i) in res:
            sm, sse = mean_se(ratios("sigma", i))
            row.update(sigma_ratio=sm, sigma_ratio_se=sse,
                       sigma_cell_db=[db_loss(r) for r in ratios("sigma", i)])
        rows.append(row)
    total = time.monotonic() - t_start

    sig = f"{args.sigma_check:g}"
    print("## fsdiff against the ITU-R P.526 single knife edge\n")
    print(f"{version}; f = {FREQUENCY:g} Hz, λ = {WAVELENGTH:.6f} m, d1 = d2 = {D1:g} m, "
          f"transmitter (0, {TX_Y:g}, {-D1:g}) m (1 W/sr), screen top edge y = {EDGE_Y:g} m, "
          f"ν = {nu_scale():.5f} m⁻¹ × h. Main renders: the screen as 30 columns of "
          f"{COLUMN_WIDTH:g} m ({len(tiled_mesh[0])} vertices, {len(tiled_mesh[1]) // 3} "
          f"triangles), σ = 25 λ, `--max-depth 2`, {CELLS} cells per receiver × "
          f"{args.spp:,} samples each, × {spp_factor(-1):g} for ν < 0 and × {spp_factor(0):g} "
          f"for 0 ≤ ν ≤ 1.25.\n")
    print(f"Losses in dB re free space, L = −10 log10(E / E_free) of the mean over the {CELLS} "
          "cells; ± is one standard error of that mean. ITU J(ν) is the approximation of the "
          "issue (valid for ν > −0.78; J ≈ 0 below, marked 0*). Exact: Fresnel–Kirchhoff, "
          "−20 log10 |F(ν)|, for the half plane and for the real 20 m strip (its bottom edge "
          "added coherently). The last column is the render with `--no-diffraction`.\n")
    hdr = ["ν", "receiver y (m)", "fsdiff (dB)", "ITU J(ν) (dB)", "exact half plane (dB)",
           "exact 20 m strip (dB)", "fsdiff − ITU (dB)", "fsdiff − exact (dB)",
           "no diffraction: E/E_free"]
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---:|" * len(hdr))
    for r in rows:
        j = r["itu_db"]
        print("| " + " | ".join([
            f"{r['nu']:+.2f}", f"{r['y_r']:.3f}",
            fmt_loss(r["fsdiff_ratio"], r["fsdiff_ratio_se"]),
            "0*" if j is None else fmt(j), fmt(r["exact_half_plane_db"]),
            fmt(r["exact_strip_db"]), fmt(r["minus_itu_db"]), fmt(r["minus_exact_db"]),
            f"{r['no_diffraction_ratio']:.3f}"]) + " |")

    print("\n### Checks, clearly labelled (not the main result)\n")
    print(f"Same receivers and loss definition. Mesh check: the screen as one 8-vertex box, "
          f"{CELLS} cells × {args.box_spp:,} samples (its `--no-diffraction` shadow is empty "
          f"too). Sensitivity: `--sigma-wavelengths {sig}` on the tiled screen, {CELLS} cells × "
          f"{args.sigma_spp:,} samples.\n")
    hdr2 = ["ν", "main: σ = 25 λ (dB)", "8-vertex box, σ = 25 λ (dB)",
            f"σ = {sig} λ (dB)", f"σ = {sig} λ − exact (dB)", "exact half plane (dB)"]
    print("| " + " | ".join(hdr2) + " |")
    print("|" + "---:|" * len(hdr2))
    for r in rows:
        box = fmt_loss(r["box_ratio"], r["box_ratio_se"]) if "box_ratio" in r else "—"
        if "sigma_ratio" in r:
            sl = fmt_loss(r["sigma_ratio"], r["sigma_ratio_se"])
            sd = fmt(db_loss(r["sigma_ratio"]) - r["exact_half_plane_db"])
        else:
            sl = sd = "—"
        print("| " + " | ".join([f"{r['nu']:+.2f}",
                                 fmt_loss(r["fsdiff_ratio"], r["fsdiff_ratio_se"]),
                                 box, sl, sd, fmt(r["exact_half_plane_db"])]) + " |")
    if any(r.get("box_no_diffraction_ratio", 0.0) != 0.0 for r in rows):
        print("\nWarning: the 8-vertex box's shadow is not empty without diffraction.")

    def rate(kind):
        t = group_time(kind)
        return f"{group_samples(kind) / 1e6:.0f} M samples, {t:.0f} s " \
               f"({group_samples(kind) / max(t, 1e-9) / 1e3:.0f} k samples/s per core)"

    parts = [f"main {rate('main')}"]
    if args.box_spp > 0:
        parts.append(f"8-vertex box {rate('box')}")
    if args.sigma_check > 0:
        parts.append(f"σ = {sig} λ {rate('sigma')}")
    parts.append(f"no diffraction {group_time('off') + group_time('boxoff'):.0f} s")
    print(f"\nTime in fsdiff (the wall time of each single-threaded render, summed): "
          f"{'; '.join(parts)}. Wall time {total:.0f} s with {args.workers} renders in "
          f"parallel ({platform.machine()}, {os.cpu_count()} CPUs).")
    print(f"\nOne render: `fsdiff render knife_edge_tiled.gltf --irradiance-plane "
          f"{plane_name(NUS.index(1.0))} -o rx.exr --spp {main_spp[NUS.index(1.0)]} "
          f"--max-depth 2 --seed {1000 + NUS.index(1.0)}` "
          f"(the ν = 1 receiver; the script writes the scene).")
    summary = {"version": version, "wavelength_m": WAVELENGTH, "nu_per_m": nu_scale(),
               "args": vars(args), "wall_seconds": total,
               "render_seconds": {k: group_time(k) for k in ("main", "box", "sigma", "off", "boxoff")},
               "rows": rows}
    if args.workdir:
        (work / "results.json").write_text(json.dumps(summary, indent=1) + "\n")
    if tmp:
        tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
