#!/usr/bin/env python3
"""A procedural city of the FSD paper's city's character, for issue 12's benchmarks.

    python3 tools/make_city.py [--seed N] [--blocks N] [--out DIR]

Writes DIR/city.gltf and DIR/city.bin (default: scenes/, seed 1, 5 x 5
blocks: the scene shipped as scenes/city.gltf). Python's standard library
only; the same seed writes the same bytes.

What is in it (glTF, Y up, metres; the city centred on the origin):
  * a ground plane: one non-diffracting grey quad (albedo 0.3) facing up, so
    that every building stands on a non-diffracting ground;
  * towers (diffracting, albedo 0.4): closed, welded, outward-facing boxes
    whose four facades carry a grid of recessed windows (0.3 m deep), some
    with 2 m deep loggias instead; most of the triangles are theirs;
  * houses (diffracting): a box and a gable roof, two closed solids in one
    mesh, the roof's underside lying on the box's top (touching solids);
  * shops (diffracting): boxes with an awning, an open quad (a thin screen),
    in the same mesh (an open mesh);
  * defects real exports have, on purpose: two houses of one block joined
    along one vertical edge in one mesh (non-manifold), a few shops wound
    inward (every face's normal pointing into the box), one house written
    twice as two exactly coincident meshes, and a free-standing billboard
    (one open quad);
  * a transmitter mast (a thin box) with a 1 W isotropic point light on
    top (`light_units: radiometric`);
  * a camera looking down over the city (250 x 167, the paper's image size)
    and a radio-map plane `map` at 1.5 m over the whole city (2 m cells);
  * the paper's settings as the scene's defaults: lambda = 0.1 m, 16 spp,
    max depth 6.
"""
import argparse
import math
import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_scenes as ms  # noqa: E402  (the glTF builder and checks shared with the other scenes)

WAVELENGTH = 0.1      # m (the FSD paper's city)
STREET = 16.0         # m between blocks
BLOCK = 64.0          # m, a block's side
FLOOR = 3.5           # m, a tower's storey
BAY = 3.2             # m, a tower's window column
WINDOW = (1.6, 2.0)   # m, a window's width and height
RECESS = 0.3          # m, a window's depth
LOGGIA = 2.0          # m, a loggia's depth
TX_POWER = 1.0        # W, isotropic


class Mesh:
    """A welded triangle mesh: one vertex per distinct position."""

    def __init__(self):
        self.positions = []
        self.indices = []
        self.ids = {}

    def vertex(self, p):
        key = tuple(ms.f32(c) for c in p)
        if key not in self.ids:
            self.ids[key] = len(self.positions)
            self.positions.append(key)
        return self.ids[key]

    def triangle(self, a, b, c, normal):
        """Wound counter-clockwise seen from the side `normal` points to."""
        if ms.dot(ms.cross(ms.sub(b, a), ms.sub(c, a)), normal) < 0:
            b, c = c, b
        self.indices += [self.vertex(a), self.vertex(b), self.vertex(c)]

    def quad(self, a, b, c, d, normal=None):
        """The convex quad a, b, c, d (in order round it): facing `normal`,
        or, without it, counter-clockwise as given."""
        normal = normal or ms.cross(ms.sub(b, a), ms.sub(c, a))
        self.triangle(a, b, c, normal)
        self.triangle(a, c, d, normal)

    def fan(self, centre, ring, normal):
        """A convex polygon (its boundary `ring`, in order) facing `normal`,
        as a fan about `centre`."""
        for k in range(len(ring)):
            self.triangle(centre, ring[k], ring[(k + 1) % len(ring)], normal)

    def merge(self, other):
        base = len(self.positions)
        self.positions += other.positions
        self.indices += [base + k for k in other.indices]

    def flipped(self):
        m = Mesh()
        m.positions = list(self.positions)
        for k in range(0, len(self.indices), 3):
            a, b, c = self.indices[k:k + 3]
            m.indices += [a, c, b]
        return m


def box(m, lo, hi):
    """An axis-aligned closed box, outward-facing."""
    pos, idx = ms.welded_box(lo, hi)
    for k in range(0, len(idx), 3):
        m.indices += [m.vertex(pos[i]) for i in idx[k:k + 3]]


def facade_lines(length, bay, width):
    """The u coordinates of a facade's windows: one per bay, centred."""
    bays = max(1, int((length - 1.0) // bay))
    margin = (length - bays * bay) / 2
    out = []
    for k in range(bays):
        c = margin + (k + 0.5) * bay
        out.append((c - width / 2, c + width / 2))
    return out


def tower(m, x0, z0, w, d, floors, loggias):
    """A closed tower [x0, x0 + w] x [0, floors FLOOR] x [z0, z0 + d] whose
    facades carry recessed windows; `loggias`: those facades' windows are
    2 m deep loggias instead. Welded: the facades share their corner and top
    vertices, the roof and the floor are fans over their boundary."""
    h = floors * FLOOR
    vlines = [0.0]
    for f in range(floors):
        sill = f * FLOOR + 0.9
        vlines += [sill, sill + WINDOW[1]]
    vlines.append(h)
    # Facades counter-clockwise seen from above: origin, along-u, outward normal.
    faces = [((x0, z0 + d), (1, 0), (0, 1), w), ((x0 + w, z0 + d), (0, -1), (1, 0), d),
             ((x0 + w, z0), (-1, 0), (0, -1), w), ((x0, z0), (0, 1), (-1, 0), d)]
    top, bottom = [], []
    for k, ((ox, oz), (ux, uz), (nx, nz), length) in enumerate(faces):
        windows = facade_lines(length, BAY, WINDOW[0])
        ulines = [0.0] + [u for win in windows for u in win] + [length]
        depth = LOGGIA if k in loggias else RECESS

        def at(u, v, dd=0.0):
            return (ox + u * ux - dd * nx, v, oz + u * uz - dd * nz)

        for i in range(len(ulines) - 1):
            for j in range(len(vlines) - 1):
                u0, u1, v0, v1 = ulines[i], ulines[i + 1], vlines[j], vlines[j + 1]
                if i % 2 == 1 and j % 2 == 1:   # a window: its back and four jambs
                    m.quad(at(u0, v0, depth), at(u1, v0, depth), at(u1, v1, depth), at(u0, v1, depth))
                    m.quad(at(u0, v0), at(u0, v0, depth), at(u0, v1, depth), at(u0, v1))
                    m.quad(at(u1, v0, depth), at(u1, v0), at(u1, v1), at(u1, v1, depth))
                    m.quad(at(u0, v0), at(u1, v0), at(u1, v0, depth), at(u0, v0, depth))
                    m.quad(at(u0, v1, depth), at(u1, v1, depth), at(u1, v1), at(u0, v1))
                else:
                    m.quad(at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1))
        top += [at(u, h) for u in ulines[:-1]]
        bottom += [at(u, 0.0) for u in ulines[:-1]]
    m.fan((x0 + w / 2, h, z0 + d / 2), top, (0, 1, 0))
    m.fan((x0 + w / 2, 0.0, z0 + d / 2), bottom, (0, -1, 0))


def house(m, x0, z0, w, d, h, ridge):
    """A box and a gable roof (ridge along x): two closed solids in one mesh,
    the roof's underside on the box's top (touching solids, not welded)."""
    box(m, (x0, 0.0, z0), (x0 + w, h, z0 + d))
    roof = Mesh()
    gable(roof, x0, z0, w, d, h, ridge)
    m.merge(roof)


def gable(m, x0, z0, w, d, h, ridge):
    """A closed gable roof prism standing at height h."""
    zc = z0 + d / 2
    a, b = (x0, h, z0), (x0 + w, h, z0)
    c, e = (x0 + w, h, z0 + d), (x0, h, z0 + d)
    ra, rb = (x0, h + ridge, zc), (x0 + w, h + ridge, zc)
    m.quad(a, ra, rb, b, (0, 1, -1))   # the roof's south slope
    m.quad(c, rb, ra, e, (0, 1, 1))    # north slope
    m.triangle(a, e, ra, (-1, 0, 0))   # west gable
    m.triangle(b, rb, c, (1, 0, 0))    # east gable
    m.quad(a, b, c, e, (0, -1, 0))     # the roof's underside, on the box's top


def shop(m, x0, z0, w, d, h):
    """A box and an awning over its south front: an open quad tilted out."""
    box(m, (x0, 0.0, z0), (x0 + w, h, z0 + d))
    y = h - 0.8
    m.quad((x0 + 0.5, y, z0), (x0 + 0.5, y - 0.6, z0 - 2.0), (x0 + w - 0.5, y - 0.6, z0 - 2.0),
           (x0 + w - 0.5, y, z0), (0, 1, -0.3))


def build(seed: int, blocks: int):
    rng = random.Random(seed)
    b = ms.GltfBuilder()
    wall = b.add_material("concrete", (0.4, 0.4, 0.4), metallic=0.0, roughness=1.0,
                          extras={"fsdiff": {"diffraction": True}})
    ground_mat = b.add_material("ground", (0.3, 0.3, 0.3), metallic=0.0, roughness=1.0,
                                extras={"fsdiff": {"diffraction": False}})
    nodes = []
    span = blocks * BLOCK + (blocks - 1) * STREET
    origin = -span / 2
    counts = {"towers": 0, "houses": 0, "shops": 0}

    def add(name, mesh, closed):
        if closed:
            problems = ms.closed_mesh_problems(mesh.positions, mesh.indices)
            assert not problems, (name, problems[:3])
        comp = ms.UNSIGNED_SHORT if len(mesh.positions) < 65536 else ms.UNSIGNED_INT
        index = b.add_mesh(name, [(*b.add_solid(mesh.positions, mesh.indices, comp), wall)])
        nodes.append(b.add_node(name, mesh=index))
        return index

    n = blocks
    special = {"joined": (0, 1), "duplicate": (1, 0), "inward": {(0, n - 2), (n - 1, 1), (n - 2, n - 1)},
               "mast": (n // 2, n // 2)}
    for bi in range(blocks):
        for bj in range(blocks):
            x0 = origin + bi * (BLOCK + STREET)
            z0 = origin + bj * (BLOCK + STREET)
            centre = abs(bi - (blocks - 1) / 2) + abs(bj - (blocks - 1) / 2)
            kind = "towers" if centre <= 2.0 else rng.choice(["houses", "houses", "shops"])
            if (bi, bj) in (special["joined"], special["duplicate"]):
                kind = "houses"
            if (bi, bj) in special["inward"]:
                kind = "shops"
            if (bi, bj) == special["mast"]:
                kind = "mast"
            name = "block_%d_%d" % (bi, bj)
            if kind == "towers":
                for ti in range(2):
                    w, d = rng.uniform(20, 26), rng.uniform(20, 26)
                    tx = x0 + 3 + ti * 32 + rng.uniform(0, 1)
                    tz = z0 + rng.uniform(4, BLOCK - d - 4)
                    floors = rng.randint(12, 30)
                    loggias = {rng.randrange(4)} if rng.random() < 0.5 else set()
                    m = Mesh()
                    tower(m, tx, tz, w, d, floors, loggias)
                    add("%s_tower_%d" % (name, ti), m, True)
                    counts["towers"] += 1
            elif kind == "houses":
                for hi in range(3):
                    for hj in range(3):
                        w, d = rng.uniform(9, 13), rng.uniform(8, 11)
                        hx, hz = x0 + 4 + hi * 20, z0 + 4 + hj * 20
                        m = Mesh()
                        h = rng.uniform(5.5, 8.0)
                        house(m, hx, hz, w, d, h, rng.uniform(2.0, 3.5))
                        if (bi, bj) == special["joined"] and (hi, hj) == (0, 0):
                            # An annex north-east, touching along one vertical edge.
                            box(m, (hx + w, 0.0, hz + d), (hx + w + 6, h, hz + d + 6))
                        house_name = "%s_house_%d_%d" % (name, hi, hj)
                        add(house_name, m, False)
                        if (bi, bj) == special["duplicate"] and (hi, hj) == (1, 1):
                            add(house_name + "_copy", m, False)   # exactly coincident
                        counts["houses"] += 1
            elif kind == "shops":
                for si in range(3):
                    w, d, h = rng.uniform(12, 18), rng.uniform(10, 14), rng.uniform(4.0, 5.5)
                    m = Mesh()
                    shop(m, x0 + 2 + si * 21, z0 + 6, w, d, h)
                    shop(m, x0 + 2 + si * 21, z0 + 36, w, d, h + 1.0)
                    if (bi, bj) in special["inward"] and si == 1:
                        m = m.flipped()
                    add("%s_shops_%d" % (name, si), m, False)
                    counts["shops"] += 2
            else:   # the mast's block: a plaza with the mast and a billboard
                mx, mz = x0 + BLOCK / 2, z0 + BLOCK / 2
                m = Mesh()
                box(m, (mx - 0.4, 0.0, mz - 0.4), (mx + 0.4, 30.0, mz + 0.4))
                add("mast", m, True)
                board = Mesh()
                board.quad((x0 + 8, 3.0, z0 + 10), (x0 + 20, 3.0, z0 + 10), (x0 + 20, 9.0, z0 + 10),
                           (x0 + 8, 9.0, z0 + 10), (0, 0, -1))
                add("billboard", board, False)
                tx_pos = (mx, 31.0, mz)
    g = Mesh()
    half = span / 2 + 40
    g.quad((-half, 0.0, half), (half, 0.0, half), (half, 0.0, -half), (-half, 0.0, -half), (0, 1, 0))
    nodes.append(b.add_node("ground", mesh=b.add_mesh(
        "ground", [(*b.add_solid(g.positions, g.indices), ground_mat)])))
    light = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": ms.r9(TX_POWER / (4 * math.pi)),
                         "name": "transmitter", "type": "point"})
    nodes.append(b.add_node("transmitter", light=light, translation=list(tx_pos)))
    eye, target = (span * 0.75, span * 0.6, span * 0.95), (0.0, 0.0, 0.0)
    cam = b.add_camera("camera", 0.75, 250 / 167, 1.0)
    nodes.append(b.add_node("camera", camera=cam, translation=list(eye),
                            rotation=ms.look_at_quat(eye, target)))
    cells = int(round(span / 2.0))
    plane = {"name": "map", "center": [0.0, 1.5, 0.0], "normal": [0.0, 1.0, 0.0],
             "up": [0.0, 0.0, -1.0], "size": [span, span], "cells": [cells, cells],
             "hemisphere": False}
    b.add_scene("city", nodes, extras={"fsdiff": {
        "wavelength": WAVELENGTH, "irradiance_planes": [plane], "light_units": "radiometric",
        "max_depth": 6, "resolution": [250, 167], "spp": 16}})
    return b, counts


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--blocks", type=int, default=5,
                    help="blocks per side (at least 5: the special blocks must not meet)")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent.parent / "scenes")
    a = ap.parse_args(argv)
    if a.blocks < 5:
        ap.error("--blocks must be at least 5")
    b, counts = build(a.seed, a.blocks)
    doc, binary = b.build("city.bin")
    doc["asset"]["generator"] = "make_city.py (fsdiff) --seed %d --blocks %d" % (a.seed, a.blocks)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "city.gltf").write_bytes(ms.gltf_text(doc))
    (a.out / "city.bin").write_bytes(binary)
    rep = ms.check_file(a.out / "city.gltf")
    print("%s: %d triangles in %d mesh nodes (%d closed primitives); %d towers, %d houses, %d shops"
          % (a.out / "city.gltf", rep.stats["triangles"], rep.stats["mesh_nodes"],
             rep.stats["closed_primitives"], counts["towers"], counts["houses"], counts["shops"]))
    # Not closed, by design: the houses (touching solids), the shops (their
    # awnings), the billboard, the joined houses; the duplicate's pair.
    print("  %d meshes are not closed single solids (by design)" % len(rep.problems))
    return 0


if __name__ == "__main__":
    sys.exit(main())
