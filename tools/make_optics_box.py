#!/usr/bin/env python3
"""Generate scenes/optics_box.gltf (+ .bin): a star-of-David slit in a screen inside a box.

    python3 tools/make_optics_box.py            # writes scenes/optics_box.gltf + .bin
    python3 tools/make_optics_box.py --out DIR  # writes DIR/
    python3 tools/make_optics_box.py --check    # regenerate in a temp dir, compare byte for
                                                # byte with scenes/, validate; exit 1 on mismatch
    python3 tools/make_optics_box.py --summary  # print the geometry's numbers only
    python3 tools/make_optics_box.py --thickness 1e-4 --out /tmp/thin   # a variant

Scene (metres, Y up; docs/OPTICS_BOX.md describes it and what it looks like):

  * a box x in [-1, 1], y in [0, 2], z in [-1, 1], open at z = +1: floor,
    ceiling, left, right and back (z = -1) walls, one quad each, normals into
    the box, Lambert albedo 0.8, not diffracting;
  * a screen across the box at z = 0 (x in [-1, 1], y in [0, 2]), 1 mm thick
    (z in [-0.5, 0.5] mm), Lambert albedo 0.5, DIFFRACTING, with a slit along
    the outline of a hexagram (star of David: two equilateral triangles,
    12 edges) centred at (0, 1, 0), outer vertices on a circle of radius
    0.18 m, one tip on +y.  The slit is the band between that outline and
    the same outline offset inward by w = 1 mm perpendicular to every edge,
    which is the hexagram of circumradius 0.18 - 2 w = 0.178 m (every edge
    of a hexagram lies on one of six lines 0.09 m from the centre, so the
    offset moves those lines to 0.089 m).  The screen is two closed,
    welded, outward-wound solids in one primitive: the plate with the
    hexagram hole and the hexagram island;
  * a spot light (KHR_lights_punctual, radiometric) at (0, 1, 0.95) pointing
    -z, 20000 W/sr on its axis, innerConeAngle 0.2 rad, outerConeAngle
    12.5 deg = 0.2182 rad (the whole slit is inside the inner cone: the tips
    are 0.1873 rad off the axis);
  * a camera `wall` at (0, 1, -0.1) looking -z at the back wall,
    yfov = 2 atan(0.5 / 0.9) (it sees 1 m x 1 m of the wall), aspect 1;
  * irradiance planes `wall` (light tracing) and `wall_paths` (paths from the
    cells): 1 m x 1 m at z = -0.999 facing +z, centred (0, 1), 256 x 256
    cells of 3.906 mm, planar irradiance (hemisphere);
  * wavelength 0.1 mm, sigma 25 wavelengths (2.5 mm; footprint R_f = 7.5 mm),
    black background.

Triangulation.  A hexagram whose concave vertices lie at distance s = R/sqrt(3)
from its centre is a polygon of the triangular lattice of spacing s/n
(basis (h, 0), (h/2, h sqrt(3)/2), n = 5 here: h = 20.8 mm): its concave
vertices are the lattice points n e1, n e2, ... and its tips their sums.  So
the island is the set of lattice triangles inside the inner hexagram (its own
lattice, spacing s'/n), and the plate near the hole is the set of lattice
triangles inside a lattice hexagon of 2n + 2 = 12 spacings (apothem 0.216 m)
and outside the outer hexagram: equilateral triangles of 2.08 cm (2.06 cm on
the island) everywhere within 3.6 cm of the slit, no T-junctions (every
triangle's vertices are lattice points, every boundary segment one lattice
step).  Between that hexagon and the screen's 2 m x 2 m outline the plate is
a zipper of large triangles (by angle about the centre) from the hexagon's
72 boundary points to 16 points on the outline (corners and quarter points).
Walls: one quad per boundary segment.  Each solid is asserted closed and
outward-facing (tools/make_scenes.py's closed_mesh_problems), the sum of the
triangle areas of every face equals its polygon's area, and no triangle is
degenerate.

Light units are radiometric (`light_units`), so the spot's intensity is W/sr.
The glTF writer and validator are tools/make_scenes.py's (imported from
beside this file, without writing bytecode).  Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True

NAME = "optics_box"
BOX = {"x": (-1.0, 1.0), "y": (0.0, 2.0), "z": (-1.0, 1.0), "albedo": 0.8}
SCREEN = {"z": 0.0, "thickness": 1e-3, "albedo": 0.5}
STAR = {"center": (0.0, 1.0), "r_out": 0.18, "slit": 1e-3, "n": 5, "hexagon_steps": 12,
        "outline_cuts": 4}
LIGHT = {"position": (0.0, 1.0, 0.95), "intensity": 20000.0, "inner": 0.2,
         "outer": math.radians(12.5)}
CAMERA = {"position": (0.0, 1.0, -0.1), "yfov": 2.0 * math.atan(0.5 / 0.9), "znear": 0.01}
PLANE = {"center": [0.0, 1.0, -0.999], "normal": [0.0, 0.0, 1.0], "up": [0.0, 1.0, 0.0],
         "size": [1.0, 1.0], "cells": [256, 256], "hemisphere": True}
SETTINGS = {"wavelength": 1e-4, "sigma_wavelengths": 25.0, "background": [0.0, 0.0, 0.0],
            "light_units": "radiometric", "max_depth": 8, "resolution": [256, 256], "spp": 16}
SQ3 = math.sqrt(3.0)


def import_make_scenes():
    here = Path(__file__).resolve().parent / "make_scenes.py"
    if not here.is_file():
        sys.exit("make_optics_box: %s not found" % here)
    spec = importlib.util.spec_from_file_location("make_scenes", here)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["make_scenes"] = mod
    spec.loader.exec_module(mod)
    return mod


# --------------------------------------------------------------------------
# 2D geometry on the triangular lattice (lattice coordinates are integers)

def in_hexagram(ic, jc, n):
    """Is the lattice-coordinate point (ic, jc) (a triangle's centroid) inside
    the hexagram with concave vertices at lattice distance n?  The hexagram is
    the union of the triangle {i >= -n, j >= -n, i + j <= n} (tips at 90, 210,
    330 degrees) and {i <= n, j <= n, i + j >= -n} (tips at 30, 150, 270)."""
    up = ic >= -n and jc >= -n and ic + jc <= n
    down = ic <= n and jc <= n and ic + jc >= -n
    return up or down


def in_hexagon(ic, jc, m):
    """Inside the lattice hexagon with vertices (m, 0), (0, m), (-m, m), ... (at 60 k degrees)."""
    return abs(ic) <= m and abs(jc) <= m and abs(ic + jc) <= m


def lattice_triangles(inside, reach):
    """Lattice triangles (as lattice-point triples, counter-clockwise) whose
    centroid satisfies inside(ic, jc); lattice coordinates within +-reach."""
    tris = []
    for j in range(-reach, reach):
        for i in range(-reach, reach):
            if inside(i + 1.0 / 3.0, j + 1.0 / 3.0):        # up triangle
                tris.append(((i, j), (i + 1, j), (i, j + 1)))
            if inside(i + 2.0 / 3.0, j + 2.0 / 3.0):        # down triangle
                tris.append(((i + 1, j), (i + 1, j + 1), (i, j + 1)))
    return tris


def tri_area(a, b, c):
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def hexagram_vertices(r_out):
    """The 12 outline vertices (local x, y about the centre), counter-clockwise
    from the tip on +y: tips at radius r_out, concave vertices at r_out/sqrt 3."""
    out = []
    for k in range(12):
        ang = math.pi / 2 + k * math.pi / 6
        r = r_out if k % 2 == 0 else r_out / SQ3
        out.append((r * math.cos(ang), r * math.sin(ang)))
    return out


def polygon_area(poly):
    return 0.5 * sum(poly[i][0] * poly[(i + 1) % len(poly)][1] - poly[(i + 1) % len(poly)][0] * poly[i][1]
                     for i in range(len(poly)))


class Mesh2D:
    """Vertices (2D, local) and counter-clockwise triangles of one flat face."""

    def __init__(self):
        self.pts: list[tuple[float, float]] = []
        self.ids: dict = {}
        self.tris: list[tuple[int, int, int]] = []

    def vid(self, key, xy):
        if key not in self.ids:
            self.ids[key] = len(self.pts)
            self.pts.append(xy)
        return self.ids[key]

    def add(self, a, b, c):
        assert tri_area(self.pts[a], self.pts[b], self.pts[c]) > 0, "clockwise or degenerate triangle"
        self.tris.append((a, b, c))

    def boundary(self):
        """Directed boundary edges (material on the left), in a fixed order."""
        directed = {}
        for t in self.tris:
            for u, v in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                directed[(u, v)] = directed.get((u, v), 0) + 1
        edges = [(u, v) for (u, v), c in directed.items() if (v, u) not in directed]
        assert all(directed[e] == 1 for e in edges)
        return edges

    def area(self):
        return sum(tri_area(*(self.pts[i] for i in t)) for t in self.tris)


def lattice_point(h, i, j):
    return ((i + 0.5 * j) * h, (0.5 * SQ3 * j) * h)


def island_mesh(r_out, n):
    """The hexagram of circumradius r_out as lattice triangles (spacing s/n)."""
    h = r_out / SQ3 / n
    m = Mesh2D()
    for tri in lattice_triangles(lambda ic, jc: in_hexagram(ic, jc, n), 2 * n + 1):
        a, b, c = (m.vid(("L",) + p, lattice_point(h, *p)) for p in tri)
        m.add(a, b, c)
    return m, h


def plate_mesh(r_out, n, hex_steps, half, cuts):
    """The square |x|, |y| <= half minus the hexagram of circumradius r_out:
    lattice triangles between the hexagram and the lattice hexagon of
    hex_steps spacings, then a zipper to the square (corners and `cuts`
    pieces per side)."""
    h = r_out / SQ3 / n
    m = Mesh2D()
    inside = lambda ic, jc: in_hexagon(ic, jc, hex_steps) and not in_hexagram(ic, jc, n)
    for tri in lattice_triangles(inside, hex_steps + 1):
        a, b, c = (m.vid(("L",) + p, lattice_point(h, *p)) for p in tri)
        m.add(a, b, c)
    # hexagon boundary points, counter-clockwise from (hex_steps, 0)
    M = hex_steps
    corners = [(M, 0), (0, M), (-M, M), (-M, 0), (0, -M), (M, -M)]
    ring = []
    for k in range(6):
        (i0, j0), (i1, j1) = corners[k], corners[(k + 1) % 6]
        for t in range(M):
            ring.append((i0 + (i1 - i0) * t // M, j0 + (j1 - j0) * t // M))
    inner = [m.ids[("L",) + p] for p in ring]
    # outer square, counter-clockwise from (half, 0)
    sq = []
    side_pts = [(-half + 2.0 * half * q / cuts) for q in range(cuts)]
    for x in side_pts:                      # bottom edge, left to right
        sq.append((x, -half))
    for y in side_pts:                      # right edge, bottom to top
        sq.append((half, y))
    for x in side_pts:                      # top edge, right to left
        sq.append((-x, half))
    for y in side_pts:                      # left edge, top to bottom
        sq.append((-half, -y))
    outer = [m.vid(("S", q), p) for q, p in enumerate(sq)]
    angle = lambda v: math.atan2(m.pts[v][1], m.pts[v][0]) % (2 * math.pi)
    # start both rings at their first vertex at angle >= 0 (both have one at angle 0)
    i0 = min(range(len(inner)), key=lambda q: angle(inner[q]))
    o0 = min(range(len(outer)), key=lambda q: angle(outer[q]))
    assert angle(inner[i0]) == 0.0 and angle(outer[o0]) == 0.0
    P = inner[i0:] + inner[:i0]
    Q = outer[o0:] + outer[:o0]
    ang = lambda v, wrap: 2 * math.pi if wrap else angle(v)
    i = j = 0
    while i < len(P) or j < len(Q):
        ni = ang(P[(i + 1) % len(P)], i + 1 == len(P)) if i < len(P) else math.inf
        nj = ang(Q[(j + 1) % len(Q)], j + 1 == len(Q)) if j < len(Q) else math.inf
        p, q = P[i % len(P)], Q[j % len(Q)]
        if ni <= nj:
            m.add(p, q, P[(i + 1) % len(P)])
            i += 1
        else:
            m.add(p, q, Q[(j + 1) % len(Q)])
            j += 1
    return m, h


def extrude(m2: Mesh2D, to3d, z0, z1):
    """A closed solid from a 2D face: top at z1 (normal +z), bottom at z0
    (normal -z), one wall quad per boundary edge (outward: to the right of the
    edge).  Returns (positions, indices)."""
    n = len(m2.pts)
    pos = [to3d(p, z0) for p in m2.pts] + [to3d(p, z1) for p in m2.pts]
    idx = []
    for a, b, c in m2.tris:
        idx += [a + n, b + n, c + n]           # top, counter-clockwise seen from +z
        idx += [a, c, b]                       # bottom, counter-clockwise seen from -z
    for a, b in m2.boundary():
        idx += [a, b, b + n, a, b + n, a + n]
    return pos, idx


# --------------------------------------------------------------------------

def build(ms, report=print):
    b = ms.GltfBuilder()
    white = b.add_material("wall_white", (BOX["albedo"],) * 3, metallic=0.0, roughness=1.0)
    grey = ms.diffracting_material(b, "screen", SCREEN["albedo"])

    (x0, x1), (y0, y1), (z0, z1) = BOX["x"], BOX["y"], BOX["z"]
    room = ms.box_quad_xz(y0, x0, x1, z0, z1, up=True)
    room.merge(ms.box_quad_xz(y1, x0, x1, z0, z1, up=False))
    room.merge(ms.Geometry().add_quad((x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (0, 0, 1)))
    room.merge(ms.Geometry().add_quad((x0, y0, z1), (x0, y0, z0), (x0, y1, z0), (x0, y1, z1), (1, 0, 0)))
    room.merge(ms.Geometry().add_quad((x1, y0, z0), (x1, y0, z1), (x1, y1, z1), (x1, y1, z0), (-1, 0, 0)))
    box_mesh = b.add_mesh("box", [(*b.add_geometry(room), white)])

    S = STAR
    cx, cy = S["center"]
    half = 0.5 * (x1 - x0)
    assert cx == 0.5 * (x0 + x1) and cy == 0.5 * (y0 + y1) and half == 0.5 * (y1 - y0)
    r_in = S["r_out"] - 2.0 * S["slit"]     # offset of every edge line by w: circumradius - 2 w
    plate2d, h_plate = plate_mesh(S["r_out"], S["n"], S["hexagon_steps"], half, S["outline_cuts"])
    island2d, h_island = island_mesh(r_in, S["n"])
    # areas: the faces tile their polygons
    star_out, star_in = hexagram_vertices(S["r_out"]), hexagram_vertices(r_in)
    a_out, a_in = polygon_area(star_out), polygon_area(star_in)
    assert abs(plate2d.area() - ((2 * half) ** 2 - a_out)) < 1e-12
    assert abs(island2d.area() - a_in) < 1e-12
    # lattice outline vertices coincide with the analytic hexagram
    for poly, m2 in ((star_out, plate2d), (star_in, island2d)):
        for vx, vy in poly:
            assert min(math.hypot(px - vx, py - vy) for px, py in m2.pts) < 1e-15
    zs0, zs1 = SCREEN["z"] - 0.5 * SCREEN["thickness"], SCREEN["z"] + 0.5 * SCREEN["thickness"]
    to3d = lambda p, z: (cx + p[0], cy + p[1], z)
    plate = extrude(plate2d, to3d, zs0, zs1)
    island = extrude(island2d, to3d, zs0, zs1)
    for name, solid in (("plate", plate), ("island", island)):
        probs = ms.closed_mesh_problems(*solid)
        assert not probs, (name, probs)
    screen_mesh = ms.add_solid_checked(b, "screen", ms.merge_solids(plate, island), grey)

    L = LIGHT
    spot = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": L["intensity"], "name": "spot",
                        "spot": {"innerConeAngle": L["inner"], "outerConeAngle": ms.r9(L["outer"])},
                        "type": "spot"})
    cam = b.add_camera("wall", ms.r9(CAMERA["yfov"]), 1.0, CAMERA["znear"])
    nodes = [
        b.add_node("box", mesh=box_mesh),
        b.add_node("screen", mesh=screen_mesh),
        b.add_node("spot", light=spot, translation=L["position"]),     # shines down -Z
        b.add_node("wall", camera=cam, translation=CAMERA["position"]),  # looks down -Z
    ]
    planes = [dict(PLANE, name="wall", light_tracing=True), dict(PLANE, name="wall_paths", light_tracing=False)]
    b.add_scene(NAME, nodes, extras={"fsdiff": dict(SETTINGS, irradiance_planes=planes)})

    # ---- numbers for the doc
    def max_edge_near(m2, dist):
        worst = 0.0
        for t in m2.tris:
            ps = [m2.pts[i] for i in t]
            if min(math.hypot(*p) for p in ps) < S["r_out"] + dist:
                worst = max(worst, max(math.dist(ps[k], ps[(k + 1) % 3]) for k in range(3)))
        return worst
    tips_angle = math.atan2(S["r_out"], L["position"][2] - SCREEN["z"])
    slit_area = a_out - a_in
    report("hexagram: tips at %.4f m, concave vertices at %.5f m; inner (offset 1 mm): %.4f / %.5f m"
           % (S["r_out"], S["r_out"] / SQ3, r_in, r_in / SQ3))
    report("slit: area %.6e m^2 (outline %.5f m x w %.4f m would be %.6e), edge lengths %.5f / %.5f m"
           % (slit_area, 12 * S["r_out"] / SQ3, S["slit"], 12 * S["r_out"] / SQ3 * S["slit"],
              S["r_out"] / SQ3, r_in / SQ3))
    report("plate: %d vertices, %d face triangles per side (lattice spacing %.5f m, hexagon apothem %.4f m); "
           "island: %d vertices, %d per side (spacing %.5f m)"
           % (len(plate2d.pts), len(plate2d.tris), h_plate, S["hexagon_steps"] * h_plate * SQ3 / 2,
              len(island2d.pts), len(island2d.tris), h_island))
    report("longest triangle edge of any plate triangle with a vertex within 3 cm of the star's "
           "circumcircle: %.4f m" % max_edge_near(plate2d, 0.03))
    report("slit tips %.4f rad off the spot's axis (inner cone %.4f, outer %.4f rad)"
           % (tips_angle, L["inner"], L["outer"]))
    return b


def generate(ms, out: Path, report=print) -> list[Path]:
    doc, binary = build(ms, report).build(NAME + ".bin")
    doc["asset"]["generator"] = "fsdiff tools/make_optics_box.py"
    out.mkdir(parents=True, exist_ok=True)
    g, bn = out / (NAME + ".gltf"), out / (NAME + ".bin")
    g.write_bytes(ms.gltf_text(doc))
    bn.write_bytes(binary)
    return [g, bn]


def main(argv=None) -> int:
    repo = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[2:]))
    ap.add_argument("--out", type=Path, default=repo / "scenes", help="output directory (default scenes/)")
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temp dir, compare with --out byte for byte, validate")
    ap.add_argument("--summary", action="store_true", help="print the geometry's numbers, write nothing")
    ap.add_argument("--thickness", type=float, default=SCREEN["thickness"],
                    help="screen thickness, m (default 1e-3; a variant for experiments: write it with "
                    "--out elsewhere, --check compares the default scene)")
    args = ap.parse_args(argv)
    if args.check and args.thickness != SCREEN["thickness"]:
        sys.exit("make_optics_box: --check compares the default scene; drop --thickness")
    SCREEN["thickness"] = args.thickness
    ms = import_make_scenes()
    if args.summary:
        build(ms)
        return 0
    if args.check:
        failures = []
        with tempfile.TemporaryDirectory() as tmp:
            for p in generate(ms, Path(tmp), report=lambda *_: None):
                ref = args.out / p.name
                if not ref.is_file():
                    failures.append("%s: missing in %s" % (p.name, args.out))
                elif ref.read_bytes() != p.read_bytes():
                    failures.append("%s: differs from a fresh generation" % p.name)
        gl = args.out / (NAME + ".gltf")
        if gl.is_file():
            rep = ms.check_file(gl)
            failures += ["%s: %s" % (gl.name, e) for e in rep.problems]
            failures += ["%s: warning: %s" % (gl.name, w) for w in rep.warnings]
            print("%s ok=%s triangles=%d mesh_nodes=%d closed=%d"
                  % (gl.name, not rep.problems, rep.stats["triangles"], rep.stats["mesh_nodes"],
                     rep.stats["closed_primitives"]))
        for f in failures:
            print("FAIL", f)
        print("check: %s" % ("FAILED" if failures else "files match and validate"))
        return 1 if failures else 0
    for p in generate(ms, args.out):
        print("wrote %s (%d bytes)" % (p, p.stat().st_size))
    rep = ms.check_file(args.out / (NAME + ".gltf"))
    for e in rep.problems + rep.warnings:
        print("  FAIL" if e in rep.problems else "  warning", e)
    print("validation: ok=%s triangles=%d closed=%d" % (not rep.problems, rep.stats["triangles"],
                                                         rep.stats["closed_primitives"]))
    return 1 if rep.problems else 0


if __name__ == "__main__":
    sys.exit(main())
