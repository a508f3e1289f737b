#!/usr/bin/env python3
"""Generate street_canyon.gltf (+ .bin): Sionna RT's `simple_street_canyon` for fsdiff.

    python3 make_street_canyon.py [--out DIR] [--scene-xml FILE] [--tx canyon|tutorial|X,Y,Z]
                                  [--ground black|grey|none] [--sink METRES] [--fsdiff-repo DIR]

Reads the scene that ships inside the `sionna-rt` package (its Mitsuba XML file
and the PLY meshes it names), checks that every building is an axis-aligned box
and the floor a horizontal rectangle, prints what it read, and writes a glTF 2.0
scene for fsdiff (docs/SCENE_FORMAT.md) with the same geometry:

  * the six buildings as closed, welded, outward-wound boxes (8 vertices,
    12 triangles each) generated from the extents read from the PLY files, each
    with a black (baseColor 0) diffracting material named after its Sionna
    material (ITU type and slab thickness kept in the material's `extras.sionna`,
    which fsdiff ignores);
  * the floor as one non-diffracting quad facing up: black by default (no
    ground reflection: what Sionna computes with specular_reflection=False),
    `--ground grey` for a Lambertian albedo-0.3 ground, `--ground none` for free
    space (as scenes/radio_building.gltf does: a non-diffracting ground leaves
    the boxes' bottom edges diffracting, docs/DIFFRACTION.md "Limits");
  * one isotropic point transmitter of 1 W: intensity 1 / (4 pi) W/sr
    (`light_units: radiometric`);
  * the irradiance plane `map`: 180 m x 120 m at 1.5 m height, 1 m cells,
    scalar irradiance (whole sphere, an isotropic receiver), the grid Sionna's
    RadioMapSolver(center=[0, 0, 1.5], orientation=[0, 0, 0], size=[180, 120],
    cell_size=[1, 1]) uses;
  * frequency 3.5 GHz (Sionna's scene default) in scenes[0].extras.fsdiff.

Coordinates: Sionna (Mitsuba scene as Sionna uses it) is z up, glTF is y up.
A Sionna point (x, y, z) becomes the glTF point (x, z, -y): the rotation of
-90 degrees about +x (determinant +1, so windings and outward normals are kept;
Sionna's north +y becomes glTF -z).  Heights are kept as Sionna's absolute z
(the floor is at z = -0.0308 m, the map at z = 1.5 m as in Sionna).

Map cells: fsdiff's column c is Sionna's column c (x = -90 + c + 0.5 m); fsdiff's
row r is Sionna's row 119 - r (fsdiff row 0 is the north edge, y = +59.5 m;
Sionna's row 0 the south edge, y = -59.5 m): compare np.flipud(fsdiff_E) with
Sionna's path_gain[tx].  For a 1 W isotropic transmitter and an isotropic
receiver, Sionna's path gain = E [W m^-2] * lambda^2 / (4 pi).

Attribution: the geometry is derived from the `simple_street_canyon` scene of
Sionna RT (https://github.com/nvlabs/sionna-rt, PyPI `sionna-rt`),
Copyright (c) 2021-2026 NVIDIA CORPORATION & AFFILIATES, licensed under the
Apache License 2.0.  This script does not copy Sionna's files: it reads them
where the package is installed and writes only box extents derived from them;
the generated glTF carries the same notice in asset.copyright.

The glTF writer and validator are those of fsdiff's tools/make_scenes.py,
imported from beside this file or from --fsdiff-repo (without writing
bytecode there).  Python 3.11 standard library only; Sionna itself is not
imported (only its installed data files are read).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import importlib.util
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

sys.dont_write_bytecode = True  # importing make_scenes must not leave __pycache__ in the fsdiff tree

SCENE_NAME = "simple_street_canyon"
SIONNA_DIST = "sionna-rt"
FREQUENCY = 3.5e9                       # Hz (issue 11; also Sionna's scene default)
C0 = 299792458.0
TX_POWER = 1.0                          # W, isotropic
MAP = {"center_xy": (0.0, 0.0), "height": 1.5, "size": (180.0, 120.0), "cell": 1.0}
TX_HEIGHT = 10.0                        # m (Sionna z) for the proposed in-canyon transmitter
# Transmitter of Sionna's own tutorials on this scene (Sionna 0.x "Tutorial on
# Diffraction", section "Coverage Maps with Diffraction", and "Tutorial on
# Scattering"): 2.9 m above building_3's roof (top z = 29.10 m), 1.7 m and 1.4 m
# from its east and canyon-side (south) edges: a rooftop site, not in the canyon.
TUTORIAL_TX = (-33.0, 11.0, 32.0)
COPYRIGHT = ("Geometry derived from the simple_street_canyon scene of Sionna RT, "
             "Copyright (c) 2021-2026 NVIDIA CORPORATION & AFFILIATES, Apache License 2.0 "
             "(https://github.com/nvlabs/sionna-rt)")


# --------------------------------------------------------------------------
# fsdiff's glTF helpers

def import_make_scenes(repo: Path):
    here = Path(__file__).resolve().parent
    for cand in (here / "make_scenes.py", repo / "tools" / "make_scenes.py"):
        if cand.is_file():
            spec = importlib.util.spec_from_file_location("make_scenes", cand)
            mod = importlib.util.module_from_spec(spec)
            sys.modules["make_scenes"] = mod
            spec.loader.exec_module(mod)
            return mod, cand
    sys.exit("make_street_canyon: tools/make_scenes.py not found beside this script or in %s "
             "(give --fsdiff-repo)" % repo)


# --------------------------------------------------------------------------
# reading Sionna's scene

def find_scene_xml() -> Path:
    """The scene XML inside the installed sionna-rt package, found through the
    package metadata of the running interpreter (without importing sionna,
    whose import starts Dr.Jit)."""
    try:
        dist = importlib.metadata.distribution(SIONNA_DIST)
    except importlib.metadata.PackageNotFoundError:
        sys.exit("make_street_canyon: package %r is not installed for %s; run this with the venv's "
                 "python or give --scene-xml" % (SIONNA_DIST, sys.executable))
    p = Path(dist.locate_file("sionna/rt/scenes/%s/%s.xml" % (SCENE_NAME, SCENE_NAME)))
    if not p.is_file():
        sys.exit("make_street_canyon: %s not found in %s %s" % (p, SIONNA_DIST, dist.version))
    return p


PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
             "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
             "float": "f", "float32": "f", "double": "d", "float64": "d"}


def read_ply(path: Path):
    """Vertices (x, y, z) and faces (index tuples) of a binary PLY file."""
    data = path.read_bytes()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        sys.exit("%s: not a PLY file" % path)
    end = data.index(b"\n", end) + 1
    elements, order = [], "<"
    for line in data[:end].decode("ascii").splitlines():
        t = line.split()
        if not t:
            continue
        if t[0] == "format":
            if t[1] not in ("binary_little_endian", "binary_big_endian"):
                sys.exit("%s: PLY format %s not supported" % (path, t[1]))
            order = "<" if t[1] == "binary_little_endian" else ">"
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property":
            elements[-1][2].append(t[1:])
    off, out = end, {}
    for name, count, props in elements:
        rows = []
        for _ in range(count):
            row = {}
            for p in props:
                if p[0] == "list":
                    cf, vf = order + PLY_TYPES[p[1]], PLY_TYPES[p[2]]
                    (n,) = struct.unpack_from(cf, data, off)
                    off += struct.calcsize(cf)
                    fmt = "%s%d%s" % (order, n, vf)
                    row[p[3]] = struct.unpack_from(fmt, data, off)
                    off += struct.calcsize(fmt)
                else:
                    fmt = order + PLY_TYPES[p[0]]
                    (row[p[1]],) = struct.unpack_from(fmt, data, off)
                    off += struct.calcsize(fmt)
            rows.append(row)
        out[name] = rows
    if off != len(data):
        sys.exit("%s: %d bytes after the last PLY element" % (path, len(data) - off))
    verts = [(r["x"], r["y"], r["z"]) for r in out.get("vertex", [])]
    faces = [r.get("vertex_indices", r.get("vertex_index")) for r in out.get("face", [])]
    return verts, faces


def read_scene(xml_path: Path):
    """[(shape id, PLY path, material id)], {material id: {type, thickness}}."""
    root = ET.parse(xml_path).getroot()
    materials = {}
    for bsdf in root.iter("bsdf"):
        vals = {c.get("name"): c.get("value") for c in bsdf if c.tag in ("string", "float")}
        materials[bsdf.get("id")] = {"bsdf": bsdf.get("type"), "itu_type": vals.get("type"),
                                     "thickness": float(vals["thickness"]) if "thickness" in vals else None}
    shapes = []
    for sh in root.iter("shape"):
        if sh.get("type") != "ply":
            sys.exit("%s: shape %s of type %s not supported" % (xml_path, sh.get("id"), sh.get("type")))
        if sh.find("transform") is not None:
            sys.exit("%s: shape %s has a transform (not supported)" % (xml_path, sh.get("id")))
        fname = [c.get("value") for c in sh if c.tag == "string" and c.get("name") == "filename"][0]
        ref = sh.find("ref")
        shapes.append((sh.get("id"), xml_path.parent / fname, ref.get("id") if ref is not None else None))
    return shapes, materials


def bbox(verts):
    return (tuple(min(v[k] for v in verts) for k in range(3)),
            tuple(max(v[k] for v in verts) for k in range(3)))


def signed_volume(verts, faces):
    vol = 0.0
    for f in faces:
        for k in range(1, len(f) - 1):
            a, b, c = verts[f[0]], verts[f[k]], verts[f[k + 1]]
            vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
    return vol


def check_box(name, verts, faces):
    """The mesh is exactly the axis-aligned box of its bounding box: its
    vertices are the 8 corners, every face lies in one of the 6 sides and the
    faces cover each side's area once."""
    lo, hi = bbox(verts)
    corners = {(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])}
    if set(verts) != corners or len(verts) != 8:
        sys.exit("%s: the vertices are not the 8 corners of an axis-aligned box" % name)
    area = {}
    for f in faces:
        sides = [(k, s) for k in range(3) for s, v in (("lo", lo[k]), ("hi", hi[k]))
                 if all(verts[i][k] == v for i in f)]
        if len(sides) != 1:
            sys.exit("%s: face %r is not on one side of the box" % (name, f))
        a, b, c = (verts[i] for i in f)
        cr = [(b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
              (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
              (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])]
        area[sides[0]] = area.get(sides[0], 0.0) + 0.5 * math.sqrt(sum(x * x for x in cr))
    ext = [hi[k] - lo[k] for k in range(3)]
    for k in range(3):
        want = ext[(k + 1) % 3] * ext[(k + 2) % 3]
        for s in ("lo", "hi"):
            if abs(area.get((k, s), 0.0) - want) > 1e-6 * want:
                sys.exit("%s: side %s%s is not covered once" % (name, "xyz"[k], s))
    return lo, hi


def check_floor(name, verts, faces):
    lo, hi = bbox(verts)
    if lo[2] != hi[2]:
        sys.exit("%s: the floor is not horizontal" % name)
    corners = {(x, y, lo[2]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])}
    if set(verts) != corners:
        sys.exit("%s: the floor is not an axis-aligned rectangle" % name)
    return lo, hi


# --------------------------------------------------------------------------

def to_gltf(p):
    """Sionna (x, y, z), z up -> glTF (x, z, -y), y up (rotation -90 deg about +x)."""
    x, y, z = p
    return (x, z, -y + 0.0)


def fmt3(v):
    return "(%s)" % ", ".join("%.4f" % (x + 0.0) for x in v)


def parse_tx(arg: str, buildings):
    if arg == "tutorial":
        return TUTORIAL_TX, "Sionna's tutorials (rooftop: 2.9 m above building_3, near its south-east corner)"
    if arg == "canyon":
        south = [b for b in buildings if b["hi"][1] < 0]
        north = [b for b in buildings if b["lo"][1] > 0]
        y0, y1 = max(b["hi"][1] for b in south), min(b["lo"][1] for b in north)
        mid = [b for b in buildings if b["lo"][0] <= 0 <= b["hi"][0]]
        x = sum((b["lo"][0] + b["hi"][0]) / 2 for b in mid) / len(mid)
        return ((round(x, 2), round((y0 + y1) / 2, 2), TX_HEIGHT),
                "proposed: main canyon centreline (y between %.3f and %.3f), mid-block of %s, %g m up"
                % (y0, y1, " and ".join(b["name"] for b in mid), TX_HEIGHT))
    try:
        v = tuple(float(s) for s in arg.split(","))
        assert len(v) == 3
    except (ValueError, AssertionError):
        sys.exit("--tx: expected canyon, tutorial or X,Y,Z (Sionna coordinates, m), got %r" % arg)
    return v, "given on the command line"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent,
                    help="output directory (default: beside this script)")
    ap.add_argument("--scene-xml", type=Path, help="Sionna's simple_street_canyon.xml "
                    "(default: found in the installed sionna-rt package)")
    ap.add_argument("--tx", default="canyon", help="transmitter: canyon (default, proposed), tutorial "
                    "(Sionna's tutorials: -33,11,32) or X,Y,Z in Sionna coordinates (z up), m")
    ap.add_argument("--ground", choices=("black", "grey", "none"), default="black",
                    help="floor: black (default), grey (Lambert 0.3) or none (free space)")
    ap.add_argument("--sink", type=float, default=0.0,
                    help="extend the buildings this many metres below the floor (> R_f = 6.4 m hides "
                    "their bottom edges from every footprint above ground; default 0: as Sionna)")
    ap.add_argument("--fsdiff-repo", type=Path, default=Path(__file__).resolve().parents[1],
                    help="fsdiff checkout whose tools/make_scenes.py to use (default: this script's)")
    args = ap.parse_args(argv)

    ms, ms_path = import_make_scenes(args.fsdiff_repo)
    xml_path = args.scene_xml or find_scene_xml()
    try:
        version = importlib.metadata.version(SIONNA_DIST)
    except importlib.metadata.PackageNotFoundError:
        version = "unknown"
    print("make_scenes: %s" % ms_path)
    print("Sionna scene: %s (%s %s)" % (xml_path, SIONNA_DIST, version))

    shapes, materials = read_scene(xml_path)
    print("materials (Sionna bsdf id: type, ITU name, slab thickness):")
    for mid, m in sorted(materials.items()):
        print("  %-9s %s, ITU %r, thickness %s m" % (mid, m["bsdf"], m["itu_type"], m["thickness"]))

    buildings, floor = [], None
    print("meshes (Sionna coordinates, z up; as the PLY files wind them):")
    for sid, ply, mat in shapes:
        verts, faces = read_ply(ply)
        name = sid[len("mesh-"):] if sid.startswith("mesh-") else sid
        if len(faces) == 2:
            lo, hi = check_floor(name, verts, faces)
            floor = {"name": name, "lo": lo, "hi": hi, "material": mat}
            kind = "floor"
            # winding of a flat mesh: the z of its (unnormalised) face normals
            nz = sum((verts[f[1]][0] - verts[f[0]][0]) * (verts[f[2]][1] - verts[f[0]][1])
                     - (verts[f[1]][1] - verts[f[0]][1]) * (verts[f[2]][0] - verts[f[0]][0]) for f in faces)
            winding = "faces wound %s" % ("up (+z)" if nz > 0 else "down (-z)")
        else:
            lo, hi = check_box(name, verts, faces)
            buildings.append({"name": name, "lo": lo, "hi": hi, "material": mat})
            kind = "box"
            vol = signed_volume(verts, faces)
            winding = "signed volume %+.1f m^3: wound %s" % (vol, "outward" if vol > 0 else "inward")
        print("  %-10s %-8s %-5s %d vertices %2d faces  x [%9.4f, %9.4f]  y [%9.4f, %9.4f]  "
              "z [%8.4f, %8.4f]  size %.3f x %.3f x %.3f  %s"
              % (name, mat, kind, len(verts), len(faces), lo[0], hi[0], lo[1], hi[1], lo[2], hi[2],
                 hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], winding))
    if floor is None or len(buildings) != 6:
        sys.exit("expected six buildings and one floor, found %d and %s" % (len(buildings), floor))
    buildings.sort(key=lambda b: b["name"])

    wavelength = C0 / FREQUENCY
    sigma = 25 * wavelength
    tx, tx_source = parse_tx(args.tx, buildings)
    inside = [b["name"] for b in buildings
              if all(b["lo"][k] < tx[k] < b["hi"][k] for k in range(3))]
    if inside:
        sys.exit("the transmitter %s is inside %s" % (fmt3(tx), inside))
    cx, cy = MAP["center_xy"]
    W, H = MAP["size"]
    cols, rows = int(round(W / MAP["cell"])), int(round(H / MAP["cell"]))
    zf = floor["lo"][2]
    in_floor = (floor["lo"][0] <= cx - W / 2 and cx + W / 2 <= floor["hi"][0]
                and floor["lo"][1] <= cy - H / 2 and cy + H / 2 <= floor["hi"][1])
    slo = tuple(min(b["lo"][k] for b in buildings + [floor]) for k in range(3))
    shi = tuple(max(b["hi"][k] for b in buildings + [floor]) for k in range(3))
    print("scene bounding box: %s .. %s; Sionna's default radio map (no center/size) would be "
          "centred at (%.3f, %.3f, 1.5) with %d x %d cells of 1 m"
          % (fmt3(slo), fmt3(shi), (slo[0] + shi[0]) / 2, (slo[1] + shi[1]) / 2,
             math.ceil(shi[0] - slo[0]), math.ceil(shi[1] - slo[1])))
    print("map: centre (%g, %g, %g), %g x %g m, %d x %d cells of %g m, inside the floor: %s"
          % (cx, cy, MAP["height"], W, H, cols, rows, MAP["cell"], in_floor))
    print("transmitter (Sionna coordinates): %s, %s" % (fmt3(tx), tx_source))
    print("frequency %.4g Hz: lambda = %.5f m, sigma = 25 lambda = %.3f m, R_f = 3 sigma = %.3f m; "
          "Sionna path gain = E * lambda^2 / (4 pi) = E %+.2f dB" %
          (FREQUENCY, wavelength, sigma, 3 * sigma, 10 * math.log10(wavelength ** 2 / (4 * math.pi))))

    # ---- glTF
    b = ms.GltfBuilder()
    mats = {}
    for bl in buildings:
        mid = bl["material"]
        if mid not in mats:
            m = materials[mid]
            mats[mid] = b.add_material(mid, (0.0, 0.0, 0.0), metallic=0.0, roughness=1.0, extras={
                "fsdiff": {"diffraction": True},
                "sionna": {"itu_type": m["itu_type"], "thickness": m["thickness"]}})
    nodes = []
    for bl in buildings:
        lo = list(bl["lo"])
        lo[2] -= args.sink
        corners = [to_gltf((x, y, z)) for x in (lo[0], bl["hi"][0]) for y in (lo[1], bl["hi"][1])
                   for z in (lo[2], bl["hi"][2])]
        glo, ghi = ms.GltfBuilder.bounds(corners)
        mesh = ms.add_solid_checked(b, bl["name"], ms.welded_box(tuple(glo), tuple(ghi)), mats[bl["material"]])
        nodes.append(b.add_node(bl["name"], mesh=mesh))
        bl["gltf"] = (glo, ghi)
    if args.ground != "none":
        fm = materials[floor["material"]]
        grey = 0.3 if args.ground == "grey" else 0.0
        fmat = b.add_material(floor["material"], (grey, grey, grey), metallic=0.0, roughness=1.0, extras={
            "fsdiff": {"diffraction": False},
            "sionna": {"itu_type": fm["itu_type"], "thickness": fm["thickness"]}})
        x0, x1 = floor["lo"][0], floor["hi"][0]
        z0, z1 = -floor["hi"][1] + 0.0, -floor["lo"][1] + 0.0     # glTF z = -Sionna y
        pos = [(x0, zf, z1), (x1, zf, z1), (x1, zf, z0), (x0, zf, z0)]   # counter-clockwise from +Y
        n = ms.cross(ms.sub(pos[1], pos[0]), ms.sub(pos[2], pos[0]))
        assert n[1] > 0 and n[0] == 0 and n[2] == 0, n
        fmesh = b.add_mesh(floor["name"], [(*b.add_solid(pos, [0, 1, 2, 0, 2, 3]), fmat)])
        nodes.append(b.add_node(floor["name"], mesh=fmesh))
    light = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": ms.r9(TX_POWER / (4 * math.pi)),
                         "name": "transmitter", "type": "point"})
    nodes.append(b.add_node("transmitter", light=light, translation=to_gltf(tx)))
    # A camera straight above the map centre looking down (glTF -Y), image up = north
    # (Sionna +y = glTF -Z), right = +x: the rotation of -90 degrees about +X.
    cam_height = 300.0
    yfov = 2 * math.atan(0.5 * (H + 20.0) / cam_height)
    cam = b.add_camera("camera", ms.r9(yfov), 1.5, 1.0)
    nodes.append(b.add_node("camera", camera=cam, translation=to_gltf((cx, cy, cam_height)),
                            rotation=ms.quat_axis_angle((1.0, 0.0, 0.0), -math.pi / 2)))
    plane = {"name": "map", "center": [cx, MAP["height"], -cy + 0.0], "normal": [0.0, 1.0, 0.0],
             "up": [0.0, 0.0, -1.0], "size": [W, H], "cells": [cols, rows], "hemisphere": False}
    b.add_scene("street_canyon", nodes, extras={"fsdiff": {
        "frequency": FREQUENCY, "irradiance_planes": [plane], "light_units": "radiometric",
        "max_depth": 3, "resolution": [600, 400], "spp": 64}})
    doc, binary = b.build("street_canyon.bin")
    doc["asset"]["generator"] = "make_street_canyon.py (fsdiff, Sionna RT simple_street_canyon)"
    doc["asset"]["copyright"] = COPYRIGHT
    doc["asset"]["extras"] = {"source": {"package": SIONNA_DIST, "version": version, "scene": SCENE_NAME,
                                         "license": "Apache-2.0", "transmitter": tx_source,
                                         "ground": args.ground, "sink": args.sink}}
    args.out.mkdir(parents=True, exist_ok=True)
    gltf, bin_path = args.out / "street_canyon.gltf", args.out / "street_canyon.bin"
    gltf.write_bytes(ms.gltf_text(doc))
    bin_path.write_bytes(binary)

    print("glTF (y up): buildings")
    for bl in buildings:
        glo, ghi = bl["gltf"]
        print("  %-10s x [%9.4f, %9.4f]  y [%8.4f, %8.4f]  z [%9.4f, %9.4f]"
              % (bl["name"], glo[0], ghi[0], glo[1], ghi[1], glo[2], ghi[2]))
    print("  floor: %s at y = %.4f" % (args.ground, zf))
    print("  transmitter at %s, intensity %.9f W/sr" % (fmt3(to_gltf(tx)), TX_POWER / (4 * math.pi)))
    print("  map: centre %s normal +Y up -Z (Sionna +y), right +X" % fmt3(plane["center"]))

    rep = ms.check_file(gltf)
    print("validation (make_scenes.check_file): ok=%s triangles=%d mesh_nodes=%d closed=%d"
          % (not rep.problems, rep.stats["triangles"], rep.stats["mesh_nodes"], rep.stats["closed_primitives"]))
    for p in rep.problems:
        print("  FAIL", p)
    for w in rep.warnings:
        print("  warning", w)
    print("wrote %s (%d bytes), %s (%d bytes)" % (gltf, gltf.stat().st_size, bin_path, bin_path.stat().st_size))
    return 1 if rep.problems else 0


if __name__ == "__main__":
    sys.exit(main())
