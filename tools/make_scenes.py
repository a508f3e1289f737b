#!/usr/bin/env python3
"""Generate the example glTF 2.0 scenes under scenes/ (reproducibly).

    python3 tools/make_scenes.py              # writes scenes/
    python3 tools/make_scenes.py --out DIR    # writes DIR/
    python3 tools/make_scenes.py --check      # regenerate in a temp dir, compare
                                              # byte for byte with scenes/ and
                                              # validate them; exit 1 on mismatch
    python3 tools/make_scenes.py --summary    # print world-space camera/light
                                              # placements of the written scenes

Files written (same bytes on every run: no timestamps, sorted JSON keys,
float32 geometry, transforms rounded to 9 decimals):

    cornell_box.gltf + cornell_box.bin   Cornell-box-like room (area light,
                                         metal box, glass icosphere)
    cornell_box.glb                      the same content as binary glTF
    point_light_room.gltf + .bin         closed room lit by a point and a
                                         spot light (KHR_lights_punctual)
    radio_building.gltf + .bin           3.5 GHz transmitter and one closed
                                         box building in free space, with a
                                         horizontal radio map (irradiance plane)
    slit.gltf + .bin                     optics, lambda = 500 nm: a 6.25 um slit
                                         in an opaque screen, plane-wave light,
                                         far-field irradiance line 2.5 cm behind
    double_slit.gltf + .bin              the same with two 3.125 um slits 12.5 um
                                         apart (centre to centre)
    star_aperture.gltf + .bin            a 5-pointed star hole (radii 30/12 um)
                                         in a 4 cm plate, far-field plane

Units are metres; light units are radiometric (see docs/SCENE_FORMAT.md):
emissive radiance = emissiveFactor * emissiveStrength in W m^-2 sr^-1,
punctual point/spot intensity in W/sr.

Besides the generator this module holds a small glTF/GLB reader and
validator (read_gltf / validate) used by --check here and by
tools/make_bad_inputs.py.  Every primitive whose material diffracts
(extras.fsdiff.diffraction) must be a closed, outward-facing solid: the
generator asserts it and the validator checks it (closed_mesh_problems:
after welding by exact position, every edge is shared by exactly two
triangles that traverse it in opposite directions, and the enclosed
signed volume is positive).  Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import base64
import json
import math
import struct
import sys
import tempfile
from pathlib import Path

GENERATOR = "fsdiff tools/make_scenes.py"

# glTF constants
FLOAT = 5126
UNSIGNED_BYTE = 5121
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
MODE_TRIANGLES = 4

COMPONENT_SIZE = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
COMPONENT_FMT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
TYPE_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
MODE_NAMES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP",
              4: "TRIANGLES", 5: "TRIANGLE_STRIP", 6: "TRIANGLE_FAN"}

GLB_MAGIC = b"glTF"
GLB_JSON = 0x4E4F534A
GLB_BIN = 0x004E4942

# Extensions fsdiff reads (what the validator accepts in extensionsRequired).
SUPPORTED_EXTENSIONS = (
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_transmission",
)

# Keys of scenes[*].extras.fsdiff and their checks (docs/SCENE_FORMAT.md).
SCENE_EXTRAS_KEYS = ("background", "far_field_wavelengths", "footprint_sigmas", "frequency",
                     "irradiance_planes", "light_units", "max_depth", "max_diffractions",
                     "max_edge_over_sigma", "max_subdivision_depth", "resolution",
                     "sigma_wavelengths", "spp", "wavelength")
# number keys: (lower bound, lower bound inclusive, upper bound)
SCENE_EXTRAS_NUMBERS = {
    "wavelength": (0.0, False, 1e6),
    "frequency": (0.0, False, 1e20),
    "sigma_wavelengths": (0.0, False, 1e6),
    "footprint_sigmas": (0.0, False, 100.0),
    "max_edge_over_sigma": (0.0, False, 100.0),
    "far_field_wavelengths": (0.0, True, 1e9),
}
# integer keys other than spp/max_depth: (min, max)
SCENE_EXTRAS_INTS = {"max_subdivision_depth": (0, 12), "max_diffractions": (0, 1024)}
IRRADIANCE_PLANE_KEYS = ("cells", "center", "hemisphere", "light_tracing", "name", "normal", "size", "up")
# Keys of materials[*].extras.fsdiff (all booleans).
MATERIAL_EXTRAS_KEYS = ("diffraction",)


# --------------------------------------------------------------------------
# small vector helpers (float64; geometry is rounded to float32 when packed)

def f32(x: float) -> float:
    """Round a Python float to the nearest float32 value."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale3(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def r9(x: float) -> float:
    """Round a transform value so that libm differences cannot change bytes."""
    v = round(x, 9)
    return 0.0 if v == 0 else v  # no "-0.0" in the JSON


def quat_axis_angle(axis, angle):
    """Unit quaternion [x, y, z, w] for a rotation of `angle` rad about `axis`."""
    ax = normalize(axis)
    s, c = math.sin(angle / 2.0), math.cos(angle / 2.0)
    q = [ax[0] * s, ax[1] * s, ax[2] * s, c]
    return [r9(v) for v in q]


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    q = [aw * bx + ax * bw + ay * bz - az * by,
         aw * by - ax * bz + ay * bw + az * bx,
         aw * bz + ax * by - ay * bx + az * bw,
         aw * bw - ax * bx - ay * by - az * bz]
    return [r9(v) for v in q]


# --------------------------------------------------------------------------
# geometry

class Geometry:
    """Triangle list with per-vertex normals; indices may be None."""

    def __init__(self):
        self.positions: list[tuple] = []
        self.normals: list[tuple] = []
        self.indices: list[int] | None = []

    def add_quad(self, p0, p1, p2, p3, expect_normal=None):
        """Quad p0..p3 counter-clockwise seen from its front side."""
        n = normalize(cross(sub(p1, p0), sub(p2, p0)))
        if expect_normal is not None:
            assert dot(n, normalize(expect_normal)) > 0.999, (p0, p1, p2, p3, n, expect_normal)
        base = len(self.positions)
        self.positions += [p0, p1, p2, p3]
        self.normals += [n] * 4
        self.indices += [base, base + 1, base + 2, base, base + 2, base + 3]
        return self

    def merge(self, other: "Geometry"):
        base = len(self.positions)
        self.positions += other.positions
        self.normals += other.normals
        self.indices += [base + i for i in other.indices]
        return self


def box_quad_xz(y, x0, x1, z0, z1, up: bool) -> Geometry:
    """Horizontal quad at height y; normal +Y if up else -Y."""
    g = Geometry()
    if up:
        g.add_quad((x0, y, z1), (x1, y, z1), (x1, y, z0), (x0, y, z0), (0, 1, 0))
    else:
        g.add_quad((x0, y, z0), (x1, y, z0), (x1, y, z1), (x0, y, z1), (0, -1, 0))
    return g


def unit_cube() -> Geometry:
    """Cube [-0.5, 0.5]^3, 24 vertices, outward normals, flat faces."""
    h = 0.5
    g = Geometry()
    g.add_quad((-h, -h, h), (h, -h, h), (h, h, h), (-h, h, h), (0, 0, 1))      # +Z
    g.add_quad((h, -h, -h), (-h, -h, -h), (-h, h, -h), (h, h, -h), (0, 0, -1))  # -Z
    g.add_quad((h, -h, h), (h, -h, -h), (h, h, -h), (h, h, h), (1, 0, 0))      # +X
    g.add_quad((-h, -h, -h), (-h, -h, h), (-h, h, h), (-h, h, -h), (-1, 0, 0))  # -X
    g.add_quad((-h, h, h), (h, h, h), (h, h, -h), (-h, h, -h), (0, 1, 0))      # +Y
    g.add_quad((-h, -h, -h), (h, -h, -h), (h, -h, h), (-h, -h, h), (0, -1, 0))  # -Y
    return g


def icosphere(subdivisions: int) -> Geometry:
    """Unit icosphere, CCW outward, smooth normals (= positions)."""
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0),
             (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    verts = [normalize(v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
             (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
             (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
             (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(verts)
                verts.append(normalize(scale3(add(verts[a], verts[b]), 0.5)))
            return cache[key]

        new_faces = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    g = Geometry()
    g.positions = list(verts)
    g.normals = list(verts)
    for a, b, c in faces:
        fn = cross(sub(verts[b], verts[a]), sub(verts[c], verts[a]))
        centroid = scale3(add(add(verts[a], verts[b]), verts[c]), 1.0 / 3.0)
        assert dot(fn, centroid) > 0, "icosphere face not CCW outward"
        g.indices += [a, b, c]
    return g


def square_pyramid_nonindexed(base: float, height: float) -> Geometry:
    """Square pyramid standing on y=0, apex at (0, height, 0); a plain
    triangle list (indices None), flat normals, CCW outward."""
    h = base / 2.0
    apex = (0.0, height, 0.0)
    c = [(-h, 0.0, h), (h, 0.0, h), (h, 0.0, -h), (-h, 0.0, -h)]  # CCW seen from +Y
    tris = []
    for i in range(4):
        tris.append((c[i], c[(i + 1) % 4], apex))          # sides
    tris.append((c[0], c[2], c[1]))                       # bottom, facing -Y
    tris.append((c[0], c[3], c[2]))
    g = Geometry()
    g.indices = None
    centre = (0.0, height / 3.0, 0.0)
    for a, b, cc in tris:
        n = normalize(cross(sub(b, a), sub(cc, a)))
        assert dot(n, sub(scale3(add(add(a, b), cc), 1.0 / 3.0), centre)) > 0
        g.positions += [a, b, cc]
        g.normals += [n, n, n]
    return g


# --------------------------------------------------------------------------
# glTF document builder

class GltfBuilder:
    """Builds one glTF document with a single buffer.  Every bufferView
    starts on a 4-byte boundary; the buffer length is a multiple of 4."""

    LISTS = ("accessors", "bufferViews", "cameras", "materials", "meshes", "nodes", "scenes")

    def __init__(self):
        self.bin = bytearray()
        self.lists: dict[str, list] = {k: [] for k in self.LISTS}
        self.lights: list[dict] = []
        self.extensions_used: set[str] = set()

    def _push(self, kind, obj) -> int:
        self.lists[kind].append(obj)
        return len(self.lists[kind]) - 1

    def _align(self, n=4):
        while len(self.bin) % n:
            self.bin.append(0)

    # --- raw data
    def add_view(self, data: bytes, target=None, stride=None) -> int:
        self._align(4)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride is not None:
            view["byteStride"] = stride
        if target is not None:
            view["target"] = target
        self.bin += data
        return self._push("bufferViews", view)

    def add_accessor(self, view, component, count, type_, byte_offset=0, vmin=None, vmax=None):
        acc = {"bufferView": view, "componentType": component, "count": count, "type": type_}
        if byte_offset:
            acc["byteOffset"] = byte_offset
        if vmin is not None:
            acc["min"] = vmin
            acc["max"] = vmax
        return self._push("accessors", acc)

    @staticmethod
    def bounds(points):
        """Per-component min/max of float32-rounded finite values."""
        lo, hi = [], []
        for k in range(3):
            vals = [f32(p[k]) for p in points if math.isfinite(f32(p[k]))]
            lo.append(min(vals))
            hi.append(max(vals))
        return lo, hi

    def add_vec3(self, points, with_bounds: bool) -> int:
        data = b"".join(struct.pack("<3f", *p) for p in points)
        view = self.add_view(data, ARRAY_BUFFER)
        lo, hi = self.bounds(points) if with_bounds else (None, None)
        return self.add_accessor(view, FLOAT, len(points), "VEC3", vmin=lo, vmax=hi)

    def add_interleaved_pn(self, points, normals) -> tuple[int, int]:
        """POSITION and NORMAL interleaved in one bufferView, byteStride 24."""
        data = b"".join(struct.pack("<6f", *p, *n) for p, n in zip(points, normals))
        view = self.add_view(data, ARRAY_BUFFER, stride=24)
        lo, hi = self.bounds(points)
        pos = self.add_accessor(view, FLOAT, len(points), "VEC3", vmin=lo, vmax=hi)
        nrm = self.add_accessor(view, FLOAT, len(points), "VEC3", byte_offset=12)
        return pos, nrm

    def add_indices(self, indices, component=UNSIGNED_SHORT) -> int:
        fmt = "<%d%s" % (len(indices), COMPONENT_FMT[component])
        view = self.add_view(struct.pack(fmt, *indices), ELEMENT_ARRAY_BUFFER)
        return self.add_accessor(view, component, len(indices), "SCALAR")

    def add_solid(self, positions, indices, index_component=UNSIGNED_SHORT):
        """A welded mesh: POSITION and indices only, no NORMAL (fsdiff shades
        with the geometric normal; glTF viewers compute flat normals)."""
        return {"POSITION": self.add_vec3(positions, True)}, self.add_indices(indices, index_component)

    def add_geometry(self, g: Geometry, index_component=UNSIGNED_SHORT, interleaved=False):
        """Returns the attributes dict and indices accessor (or None)."""
        if interleaved:
            pos, nrm = self.add_interleaved_pn(g.positions, g.normals)
        else:
            pos = self.add_vec3(g.positions, True)
            nrm = self.add_vec3(g.normals, False)
        idx = None if g.indices is None else self.add_indices(g.indices, index_component)
        return {"NORMAL": nrm, "POSITION": pos}, idx

    # --- objects
    def add_material(self, name, base, metallic=0.0, roughness=1.0, emissive=None,
                     emissive_strength=None, transmission=None, ior=None, extras=None) -> int:
        m = {"name": name,
             "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0] if len(base) == 3 else list(base),
                                      "metallicFactor": metallic,
                                      "roughnessFactor": roughness}}
        ext = {}
        if emissive is not None:
            m["emissiveFactor"] = list(emissive)
        if emissive_strength is not None:
            ext["KHR_materials_emissive_strength"] = {"emissiveStrength": emissive_strength}
        if transmission is not None:
            ext["KHR_materials_transmission"] = {"transmissionFactor": transmission}
        if ior is not None:
            ext["KHR_materials_ior"] = {"ior": ior}
        if ext:
            m["extensions"] = ext
            self.extensions_used.update(ext)
        if extras is not None:
            m["extras"] = extras
        return self._push("materials", m)

    def add_mesh(self, name, primitives) -> int:
        """primitives: list of (attributes, indices or None, material, mode or None)."""
        prims = []
        for attrs, idx, mat, *rest in primitives:
            p = {"attributes": dict(attrs), "material": mat}
            if idx is not None:
                p["indices"] = idx
            mode = rest[0] if rest else None
            if mode is not None:
                p["mode"] = mode
            prims.append(p)
        return self._push("meshes", {"name": name, "primitives": prims})

    def add_camera(self, name, yfov, aspect, znear, zfar=None) -> int:
        persp = {"aspectRatio": aspect, "yfov": yfov, "znear": znear}
        if zfar is not None:
            persp["zfar"] = zfar
        return self._push("cameras", {"name": name, "perspective": persp, "type": "perspective"})

    def add_light(self, light: dict) -> int:
        self.extensions_used.add("KHR_lights_punctual")
        self.lights.append(light)
        return len(self.lights) - 1

    def add_node(self, name, mesh=None, camera=None, light=None, translation=None,
                 rotation=None, scale=None, children=None) -> int:
        n = {"name": name}
        if mesh is not None:
            n["mesh"] = mesh
        if camera is not None:
            n["camera"] = camera
        if light is not None:
            n["extensions"] = {"KHR_lights_punctual": {"light": light}}
        if translation is not None:
            n["translation"] = [r9(v) for v in translation]
        if rotation is not None:
            n["rotation"] = list(rotation)
        if scale is not None:
            n["scale"] = [r9(v) for v in scale]
        if children:
            n["children"] = list(children)
        return self._push("nodes", n)

    def add_scene(self, name, nodes, extras=None) -> int:
        s = {"name": name}
        if nodes:
            s["nodes"] = list(nodes)
        if extras is not None:
            s["extras"] = extras
        return self._push("scenes", s)

    # --- output
    def build(self, uri: str | None) -> tuple[dict, bytes]:
        """The document and the buffer.  uri None -> GLB-style buffer."""
        self._align(4)
        doc: dict = {"asset": {"generator": GENERATOR, "version": "2.0"}, "scene": 0}
        for k in self.LISTS:
            if self.lists[k]:
                doc[k] = self.lists[k]
        if self.bin:
            buf = {"byteLength": len(self.bin)}
            if uri is not None:
                buf["uri"] = uri
            doc["buffers"] = [buf]
        if self.lights:
            doc["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        if self.extensions_used:
            doc["extensionsUsed"] = sorted(self.extensions_used)
        return doc, bytes(self.bin)


def gltf_text(doc: dict) -> bytes:
    return (json.dumps(doc, indent=1, sort_keys=True, allow_nan=False) + "\n").encode("ascii")


def glb_bytes(doc: dict, bin_data: bytes) -> bytes:
    """Binary glTF: 12-byte header, JSON chunk padded with spaces, BIN chunk
    padded with zeros; both chunk lengths are multiples of 4."""
    js = json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False).encode("ascii")
    js += b" " * (-len(js) % 4)
    out = struct.pack("<II", len(js), GLB_JSON) + js
    if bin_data:
        b = bin_data + b"\0" * (-len(bin_data) % 4)
        out += struct.pack("<II", len(b), GLB_BIN) + b
    return struct.pack("<4sII", GLB_MAGIC, 2, 12 + len(out)) + out


def data_uri(data: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii")


# --------------------------------------------------------------------------
# scene 1: Cornell box
#
# Room x in [-0.5, 0.5] (red wall at x = -0.5, green at x = +0.5), floor
# y = 0, ceiling y = 1, back wall z = -0.5, open side at z = +0.5.  The
# camera sits at (0, 0.5, 1.94) with identity rotation (looking down -Z).

CORNELL = {
    "camera_position": (0.0, 0.5, 1.94),
    "yfov": 0.69,
    "light_y": 0.998,
    "light_half_x": 0.125,   # 0.25 m x 0.20 m emitter
    "light_half_z": 0.10,
    "short_box": {"translation": (0.17, 0.15, 0.2), "yaw": -0.3, "size": (0.3, 0.3, 0.3)},
    "tall_box": {"translation": (-0.17, 0.3, -0.13), "yaw": 0.3, "size": (0.3, 0.6, 0.3)},
    "sphere_radius": 0.1,
}


def build_cornell() -> GltfBuilder:
    C = CORNELL
    b = GltfBuilder()
    white = b.add_material("white", (0.73, 0.73, 0.73))
    red = b.add_material("red", (0.63, 0.065, 0.05))
    green = b.add_material("green", (0.14, 0.45, 0.09))
    light_mat = b.add_material("light", (0.78, 0.78, 0.78), emissive=(1.0, 0.75, 0.45),
                               emissive_strength=17.0)
    metal = b.add_material("tall_box_metal", (0.91, 0.92, 0.92), metallic=1.0, roughness=0.3)
    glass = b.add_material("glass", (1.0, 1.0, 1.0), metallic=0.0, roughness=0.0,
                           transmission=1.0, ior=1.5)

    # Walls: normals point into the room.
    lo, hi = -0.5, 0.5
    whites = Geometry()
    whites.merge(box_quad_xz(0.0, lo, hi, lo, hi, up=True))                 # floor
    whites.merge(box_quad_xz(1.0, lo, hi, lo, hi, up=False))                # ceiling
    whites.add_quad((lo, 0, lo), (hi, 0, lo), (hi, 1, lo), (lo, 1, lo), (0, 0, 1))  # back wall
    left = Geometry().add_quad((lo, 0, hi), (lo, 0, lo), (lo, 1, lo), (lo, 1, hi), (1, 0, 0))
    right = Geometry().add_quad((hi, 0, lo), (hi, 0, hi), (hi, 1, hi), (hi, 1, lo), (-1, 0, 0))
    walls = b.add_mesh("walls", [(*b.add_geometry(whites), white),
                                 (*b.add_geometry(left), red),
                                 (*b.add_geometry(right), green)])

    # Emitter just below the ceiling, facing down.
    lx, lz = C["light_half_x"], C["light_half_z"]
    lamp = box_quad_xz(C["light_y"], -lx, lx, -lz, lz, up=False)
    light_mesh = b.add_mesh("ceiling_light", [(*b.add_geometry(lamp), light_mat)])

    # Boxes share one cube's accessors (two meshes, different materials).
    cube_attrs, cube_idx = b.add_geometry(unit_cube())
    short_mesh = b.add_mesh("short_box", [(cube_attrs, cube_idx, white)])
    tall_mesh = b.add_mesh("tall_box", [(cube_attrs, cube_idx, metal)])

    # Glass icosphere (2 subdivisions, 320 triangles), 32-bit indices.
    ico = icosphere(2)
    sphere_mesh = b.add_mesh("glass_sphere", [(*b.add_geometry(ico, UNSIGNED_INT), glass)])
    r = C["sphere_radius"]
    min_y = min(f32(p[1]) for p in ico.positions)
    sb = C["short_box"]
    top = sb["translation"][1] + sb["size"][1] / 2.0
    sphere_t = (sb["translation"][0], top + 0.001 - r * min_y, sb["translation"][2])

    cam = b.add_camera("camera", C["yfov"], 1.0, 0.01)
    nodes = [
        b.add_node("walls", mesh=walls),
        b.add_node("ceiling_light", mesh=light_mesh),
        b.add_node("short_box", mesh=short_mesh, translation=sb["translation"],
                   rotation=quat_axis_angle((0, 1, 0), sb["yaw"]), scale=sb["size"]),
        b.add_node("tall_box", mesh=tall_mesh, translation=C["tall_box"]["translation"],
                   rotation=quat_axis_angle((0, 1, 0), C["tall_box"]["yaw"]),
                   scale=C["tall_box"]["size"]),
        b.add_node("glass_sphere", mesh=sphere_mesh, translation=sphere_t, scale=(r, r, r)),
        b.add_node("camera", camera=cam, translation=C["camera_position"]),
    ]
    b.add_scene("cornell_box", nodes,
                extras={"fsdiff": {"max_depth": 8, "resolution": [512, 512], "spp": 64}})
    return b


# --------------------------------------------------------------------------
# scene 2: room with punctual lights
#
# Room x in [-2, 2], y in [0, 2.8], z in [-1.5, 1.5].  Table (a node
# hierarchy) centred at (0, 0, -0.4), top surface at y = 0.75.

ROOM = {
    "half_x": 2.0, "height": 2.8, "half_z": 1.5,
    "camera_position": (0.0, 1.6, 1.4),
    "camera_target": (0.0, 0.75, -0.4),
    "yfov": 1.0,
    "point_light_position": (-1.0, 2.3, 0.5),
    "spot_light_position": (0.0, 2.5, -0.4),
    "table_translation": (0.0, 0.0, -0.4),
    "table_yaw": 0.35,
    "table_height": 0.75,
}


def build_room() -> GltfBuilder:
    R = ROOM
    b = GltfBuilder()
    hx, hz, H = R["half_x"], R["half_z"], R["height"]
    m_floor = b.add_material("floor_wood", (0.45, 0.30, 0.18), roughness=0.8)
    m_ceiling = b.add_material("ceiling_white", (0.8, 0.8, 0.8))
    m_back = b.add_material("wall_blue_grey", (0.55, 0.6, 0.7))
    m_left = b.add_material("wall_yellow", (0.75, 0.7, 0.45))
    m_right = b.add_material("wall_green", (0.4, 0.55, 0.4))
    m_front = b.add_material("wall_grey", (0.7, 0.7, 0.7))
    m_table = b.add_material("table_wood", (0.5, 0.32, 0.18), roughness=0.6)
    m_ball = b.add_material("red_plastic", (0.7, 0.08, 0.06), roughness=0.4)
    m_gold = b.add_material("gold", (1.0, 0.78, 0.34), metallic=1.0, roughness=0.25)
    m_cabinet = b.add_material("cabinet_white", (0.8, 0.8, 0.78), roughness=0.7)
    m_pyramid = b.add_material("pyramid_blue", (0.1, 0.2, 0.6), roughness=0.5)

    # Closed room, all six faces facing inwards.
    floor = box_quad_xz(0.0, -hx, hx, -hz, hz, up=True)
    ceiling = box_quad_xz(H, -hx, hx, -hz, hz, up=False)
    back = Geometry().add_quad((-hx, 0, -hz), (hx, 0, -hz), (hx, H, -hz), (-hx, H, -hz), (0, 0, 1))
    front = Geometry().add_quad((hx, 0, hz), (-hx, 0, hz), (-hx, H, hz), (hx, H, hz), (0, 0, -1))
    left = Geometry().add_quad((-hx, 0, hz), (-hx, 0, -hz), (-hx, H, -hz), (-hx, H, hz), (1, 0, 0))
    right = Geometry().add_quad((hx, 0, -hz), (hx, 0, hz), (hx, H, hz), (hx, H, -hz), (-1, 0, 0))
    room = b.add_mesh("room", [(*b.add_geometry(g), m) for g, m in
                               ((floor, m_floor), (ceiling, m_ceiling), (back, m_back),
                                (left, m_left), (right, m_right), (front, m_front))])

    cube_attrs, cube_idx = b.add_geometry(unit_cube())
    table_top_mesh = b.add_mesh("table_top", [(cube_attrs, cube_idx, m_table)])
    table_leg_mesh = b.add_mesh("table_leg", [(cube_attrs, cube_idx, m_table)])
    gold_mesh = b.add_mesh("gold_box", [(cube_attrs, cube_idx, m_gold)])
    ico = icosphere(2)
    ball_mesh = b.add_mesh("red_ball", [(*b.add_geometry(ico, UNSIGNED_INT), m_ball)])
    # Cabinet: its own cube with POSITION/NORMAL interleaved (byteStride 24).
    cabinet_mesh = b.add_mesh("cabinet", [(*b.add_geometry(unit_cube(), interleaved=True),
                                           m_cabinet)])
    # Pyramid: non-indexed triangle list.
    pyramid_mesh = b.add_mesh("pyramid", [(*b.add_geometry(square_pyramid_nonindexed(0.5, 0.6)),
                                           m_pyramid)])

    th = R["table_height"]
    top_thick, leg = 0.05, 0.06
    nodes = []
    table_children = [b.add_node("table_top", mesh=table_top_mesh,
                                 translation=(0, th - top_thick / 2, 0), scale=(1.2, top_thick, 0.8))]
    for i, (sx, sz) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
        table_children.append(b.add_node(
            "table_leg_%d" % i, mesh=table_leg_mesh,
            translation=(sx * 0.55, (th - top_thick) / 2, sz * 0.35),
            scale=(leg, th - top_thick, leg)))
    ball_r = 0.12
    ball_min_y = min(f32(p[1]) for p in ico.positions)
    items = [
        b.add_node("red_ball", mesh=ball_mesh, translation=(-0.25, 0.001 - ball_r * ball_min_y, 0.1),
                   scale=(ball_r, ball_r, ball_r)),
        b.add_node("gold_box", mesh=gold_mesh, translation=(0.3, 0.091, -0.1),
                   rotation=quat_axis_angle((0, 1, 0), 0.6), scale=(0.18, 0.18, 0.18)),
    ]
    table_children.append(b.add_node("table_items", translation=(0, th, 0), children=items))
    table = b.add_node("table", translation=R["table_translation"],
                       rotation=quat_axis_angle((0, 1, 0), R["table_yaw"]), children=table_children)

    cam_pos, target = R["camera_position"], R["camera_target"]
    d = sub(target, cam_pos)
    pitch = math.atan2(d[1], -d[2])  # rotation about +X turning -Z towards d
    cam = b.add_camera("room_camera", R["yfov"], 640.0 / 480.0, 0.01, zfar=100.0)
    point = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": 2.5, "name": "point_light",
                         "type": "point"})
    spot = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": 5.0, "name": "spot_light",
                        "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.5}, "type": "spot"})
    s = math.sqrt(0.5)
    nodes = [
        b.add_node("room", mesh=room),
        table,
        b.add_node("cabinet", mesh=cabinet_mesh, translation=(1.2, 0.6, -1.2),
                   scale=(0.7, 1.2, 0.5)),
        b.add_node("pyramid", mesh=pyramid_mesh, translation=(-1.2, 0.0, -0.7),
                   rotation=quat_axis_angle((0, 1, 0), 0.4)),
        b.add_node("point_light", light=point, translation=R["point_light_position"]),
        # local -Z rotated -90 deg about +X -> world -Y (straight down)
        b.add_node("spot_light", light=spot, translation=R["spot_light_position"],
                   rotation=[r9(-s), 0.0, 0.0, r9(s)]),
        b.add_node("room_camera", camera=cam, translation=cam_pos,
                   rotation=quat_axis_angle((1, 0, 0), pitch)),
    ]
    b.add_scene("point_light_room", nodes,
                extras={"fsdiff": {"light_units": "radiometric", "max_depth": 6, "resolution": [640, 480], "spp": 64}})
    return b

# --------------------------------------------------------------------------
# diffraction scenes: closed, welded solids (POSITION + indices, no NORMAL)

def look_at_quat(eye, target, up=(0.0, 1.0, 0.0)):
    """Unit quaternion [x, y, z, w] turning a glTF camera (looking down its
    -Z, +Y up) at `eye` towards `target`.  sqrt only (no libm trig)."""
    f = normalize(sub(target, eye))
    r = normalize(cross(f, up))
    u = cross(r, f)
    # rotation matrix columns: r, u, -f
    m = [[r[0], u[0], -f[0]], [r[1], u[1], -f[1]], [r[2], u[2], -f[2]]]
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        t = math.sqrt(tr + 1.0) * 2.0
        q = [(m[2][1] - m[1][2]) / t, (m[0][2] - m[2][0]) / t, (m[1][0] - m[0][1]) / t, 0.25 * t]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        t = math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2.0
        q = [0.25 * t, (m[0][1] + m[1][0]) / t, (m[0][2] + m[2][0]) / t, (m[2][1] - m[1][2]) / t]
    elif m[1][1] > m[2][2]:
        t = math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2.0
        q = [(m[0][1] + m[1][0]) / t, 0.25 * t, (m[1][2] + m[2][1]) / t, (m[0][2] - m[2][0]) / t]
    else:
        t = math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2.0
        q = [(m[0][2] + m[2][0]) / t, (m[1][2] + m[2][1]) / t, 0.25 * t, (m[1][0] - m[0][1]) / t]
    n = math.sqrt(sum(v * v for v in q))
    sign = -1.0 if q[3] < 0 else 1.0
    return [r9(sign * v / n) for v in q]


def welded_box(lo, hi):
    """Axis-aligned box [lo, hi]: 8 shared vertices, 12 triangles,
    counter-clockwise seen from outside.  Returns (positions, indices)."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    pos = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
           (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [((0, 3, 2, 1), (0, 0, -1)), ((4, 5, 6, 7), (0, 0, 1)),
             ((0, 4, 7, 3), (-1, 0, 0)), ((1, 2, 6, 5), (1, 0, 0)),
             ((0, 1, 5, 4), (0, -1, 0)), ((3, 7, 6, 2), (0, 1, 0))]
    idx = []
    for (a, b, c, d), n in quads:
        fn = cross(sub(pos[b], pos[a]), sub(pos[c], pos[a]))
        assert dot(fn, n) > 0, ("welded_box winding", a, b, c, d)
        idx += [a, b, c, a, c, d]
    return pos, idx


def grid_box(xs, ys, zs):
    """Axis-aligned box [xs[0], xs[-1]] x [ys[0], ys[-1]] x [zs[0], zs[-1]]
    whose six faces are cut into quads at the given (sorted) coordinates:
    welded (one vertex per surface grid point), closed, counter-clockwise
    seen from outside.  Small quads where a lobe is built keep the beam's
    piece construction cheap.  Returns (positions, indices)."""
    for c in (xs, ys, zs):
        assert len(c) >= 2 and all(a < b for a, b in zip(c, c[1:])), c
    ids: dict[tuple[int, int, int], int] = {}
    pos: list[tuple] = []

    def vid(i, j, k):
        if (i, j, k) not in ids:
            ids[(i, j, k)] = len(pos)
            pos.append((xs[i], ys[j], zs[k]))
        return ids[(i, j, k)]

    idx: list[int] = []
    axes = (xs, ys, zs)
    for axis in range(3):
        u_ax, v_ax = (axis + 1) % 3, (axis + 2) % 3      # (u, v, axis) right-handed
        nu, nv = len(axes[u_ax]), len(axes[v_ax])
        for side, w in ((1, len(axes[axis]) - 1), (-1, 0)):
            for a in range(nu - 1):
                for b in range(nv - 1):
                    q = []
                    for da, db in ((0, 0), (1, 0), (1, 1), (0, 1)):   # CCW about +axis
                        ijk = [0, 0, 0]
                        ijk[axis], ijk[u_ax], ijk[v_ax] = w, a + da, b + db
                        q.append(vid(*ijk))
                    if side < 0:
                        q = q[::-1]
                    idx += [q[0], q[1], q[2], q[0], q[2], q[3]]
    return pos, idx


def merge_solids(*solids):
    pos, idx = [], []
    for p, i in solids:
        base = len(pos)
        pos += p
        idx += [base + k for k in i]
    return pos, idx


def _dir18(m: int):
    """Unit vector at m * 18 degrees, exact to the last bit on every
    platform: the values are algebraic (sqrt only, which IEEE rounds
    correctly), quadrants by exact swaps."""
    r5 = math.sqrt(5.0)
    c18, s18 = math.sqrt(10.0 + 2.0 * r5) / 4.0, (r5 - 1.0) / 4.0
    c36, s36 = (1.0 + r5) / 4.0, math.sqrt(10.0 - 2.0 * r5) / 4.0
    first = [(1.0, 0.0), (c18, s18), (c36, s36), (s36, c36), (s18, c18)]
    c, s = first[m % 5]
    for _ in range((m // 5) % 4):
        c, s = -s, c
    return c, s


def star_plate(half, inner_half, thickness, points, r_out, r_in):
    """A square plate |x|, |y| <= half, z in [-thickness/2, thickness/2],
    with a `points`-pointed star hole (outer radius r_out, inner r_in, one
    tip on +y) through it: one welded, closed, outward-facing mesh.

    Each face is triangulated in two rings, so that the triangles near the
    hole are small (|x|, |y| <= inner_half) rather than slivers across
    the whole plate:
      - between the star and an inner square of half-size inner_half: one
        sector per star edge, the part of the inner square between the rays
        from the origin through the edge's two ends.  A sector is the
        intersection of a wedge (angle pi/points < pi), the half-plane
        beyond the edge's line and the square, so it is convex and the fan
        from its star vertex triangulates it without overlap;
      - between the inner and the outer square: four convex trapezoids
        (one per side, corners joined to corners), each fanned from an
        outer corner.
    Neighbouring pieces share the vertices of their common boundary, so
    there are no gaps and no T-junctions.  Returns (positions, indices)."""
    assert points == 5, "star directions are exact multiples of 18 degrees"
    assert r_out < inner_half < half
    n = 2 * points
    star = []
    for k in range(n):
        c, s = _dir18(5 + 2 * k)          # (90 + 36 k) degrees
        r = r_out if k % 2 == 0 else r_in
        star.append((r * c, r * s))

    def square_corner(h, i):               # corner i at (45 + 90 i) degrees
        return ((h, h), (-h, h), (-h, -h), (h, -h))[i % 4]

    def on_inner_square(k):
        c, s = _dir18(5 + 2 * k)
        t = inner_half / max(abs(c), abs(s))
        return (c * t, s * t)

    # 2D vertices: the inner ring (counter-clockwise from the ray of star
    # vertex 0, at 90 degrees), then the star, then the outer corners.
    ring2d: list[tuple] = []
    ring_of_sector: list[list[int]] = []   # inner-ring vertices of sector k, CCW
    corner_id = [None] * 4                 # inner-ring index of inner corner i
    for k in range(n):
        a0 = (90 + 36 * k) % 360
        verts = [len(ring2d)]
        ring2d.append(on_inner_square(k))
        for i in range(4):
            ca = 45 + 90 * i
            if a0 < ca < a0 + 36 or a0 < ca + 360 < a0 + 36:
                corner_id[i] = len(ring2d)
                verts.append(len(ring2d))
                ring2d.append(square_corner(inner_half, i))
        ring_of_sector.append(verts)
    n_ring = len(ring2d)
    star_id = [len(ring2d) + k for k in range(n)]
    ring2d += star
    outer_id = [len(ring2d) + i for i in range(4)]
    ring2d += [square_corner(half, i) for i in range(4)]
    m = len(ring2d)

    zf, zb = -thickness / 2.0, thickness / 2.0
    pos = [(x, y, zf) for x, y in ring2d] + [(x, y, zb) for x, y in ring2d]
    F = lambda i: i          # front face z = zf, outward normal -z
    B = lambda i: i + m      # back face z = zb, outward normal +z
    idx = []

    def fan(poly):           # poly counter-clockwise in xy, convex
        nonlocal idx
        for i in range(1, len(poly) - 1):
            a, b, c = poly[0], poly[i], poly[i + 1]
            idx += [B(a), B(b), B(c)]      # back: counter-clockwise seen from +z
            idx += [F(a), F(c), F(b)]      # front: counter-clockwise seen from -z

    for k in range(n):
        k1 = (k + 1) % n
        fan([star_id[k]] + ring_of_sector[k] + [ring_of_sector[k1][0], star_id[k1]])
    for i in range(4):       # side from corner i to corner i + 1 (CCW)
        c0, c1 = corner_id[i], corner_id[(i + 1) % 4]
        inner = [(c0 + j) % n_ring for j in range((c1 - c0) % n_ring + 1)]  # CCW c0 .. c1
        fan([outer_id[i], outer_id[(i + 1) % 4]] + inner[::-1])
    for i in range(4):       # outer side walls
        a, b = outer_id[i], outer_id[(i + 1) % 4]
        idx += [F(a), F(b), B(b), F(a), B(b), B(a)]
    for k in range(n):       # the hole's walls face its axis
        a, b = star_id[(k + 1) % n], star_id[k]
        idx += [F(a), F(b), B(b), F(a), B(b), B(a)]
    for t in range(0, len(idx), 3):
        pa, pb, pc = pos[idx[t]], pos[idx[t + 1]], pos[idx[t + 2]]
        assert length(cross(sub(pb, pa), sub(pc, pa))) > 0, "degenerate star-plate triangle"
    return pos, idx


def add_solid_checked(b: GltfBuilder, name, solid, material) -> int:
    """Asserts that `solid` is closed and outward-facing, adds it as a mesh."""
    pos, idx = solid
    problems = closed_mesh_problems(pos, idx)
    assert not problems, (name, problems)
    comp = UNSIGNED_SHORT if len(pos) < 65536 else UNSIGNED_INT
    return b.add_mesh(name, [(*b.add_solid(pos, idx, comp), material)])


def diffracting_material(b: GltfBuilder, name, grey) -> int:
    return b.add_material(name, (grey, grey, grey), metallic=0.0, roughness=1.0,
                          extras={"fsdiff": {"diffraction": True}})


# --------------------------------------------------------------------------
# scene 3: radio map around one building at 3.5 GHz
#
# Free space (no ground: a non-diffracting ground would make the building's
# bottom edge a spurious diffracting edge).  lambda = c / 3.5 GHz = 85.7 mm,
# sigma = 25 lambda = 2.14 m, R_f = 3 sigma = 6.4 m.

RADIO = {
    "frequency": 3.5e9,
    "building_lo": (-10.0, 0.0, -5.0),
    "building_hi": (10.0, 15.0, 5.0),
    "transmitter": (0.0, 10.0, -40.0),
    "camera_position": (30.0, 25.0, 45.0),
    "camera_target": (0.0, 5.0, 0.0),
    "yfov": 0.7,
    "map": {"name": "map", "center": [0.0, 1.5, 20.0], "normal": [0.0, 1.0, 0.0],
            "up": [0.0, 0.0, -1.0], "size": [60.0, 60.0], "cells": [96, 96]},
}


def build_radio_building() -> GltfBuilder:
    R = RADIO
    b = GltfBuilder()
    concrete = diffracting_material(b, "concrete", 0.3)
    building = add_solid_checked(b, "building", welded_box(R["building_lo"], R["building_hi"]),
                                 concrete)
    tx = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": 1.0, "name": "transmitter",
                      "type": "point"})
    cam = b.add_camera("camera", R["yfov"], 640.0 / 480.0, 0.1)
    nodes = [
        b.add_node("building", mesh=building),
        b.add_node("transmitter", light=tx, translation=R["transmitter"]),
        b.add_node("camera", camera=cam, translation=R["camera_position"],
                   rotation=look_at_quat(R["camera_position"], R["camera_target"])),
    ]
    b.add_scene("radio_building", nodes, extras={"fsdiff": {
        "frequency": R["frequency"], "irradiance_planes": [dict(R["map"])],
        "light_units": "radiometric", "max_depth": 3, "resolution": [640, 480], "spp": 256}})
    return b


# --------------------------------------------------------------------------
# scenes 4-6: optics at lambda = 500 nm
#
# sigma = 25 lambda = 12.5 um, R_f = 3 sigma = 37.5 um.  Screens are thin
# (1 um) closed solids in the plane z = 0, lit by a plane wave travelling
# along +z; the far field is sampled on a plane 2.5 cm (50 000 lambda)
# behind the screen, facing it.  Sensor rays find the lobe only when they
# hit the screen within R_f of an edge, so every aperture fits in one
# footprint.

OPTICS = {
    "wavelength": 5e-7,
    "thickness": 1e-6,
    "slit_width": 6.25e-6,        # sigma / 2
    # Double slit: slits sigma / 4 wide, centres sigma apart, where the lobe
    # is within 3 % of the exact far field (docs/DIFFRACTION.md; slits
    # sigma / 2 wide and 2 sigma apart are 11.6 % off, their minima moved).
    "double_slit_width": 3.125e-6,
    "slit_separation": 12.5e-6,   # double slit, centre to centre
    "screen_box": 0.01,           # each screen box 1 cm x 1 cm (x, y)
    "slit_refine": 2e-4,          # slit screens' faces cut at x, y = +-200 um
    # The plate must shadow the whole 2 cm far-field plane from the plane
    # wave (a 2 mm plate would leave all but its central 13 x 13 cells
    # lit directly, at 0 dB): 4 cm x 4 cm, 1 cm of margin on every side.
    "star_plate": 0.04,
    "star_inner_square": 2e-4,    # inner triangulation ring, 200 um x 200 um
    "star_r_out": 30e-6,
    "star_r_in": 12e-6,
    "plane_z": 0.025,
    # camera on the lit side, 0.3 mm in front of the screen, looking along
    # +z at the origin; yfov = 2 atan(1/2): the image spans 0.3 mm
    "camera_position": (0.0, 0.0, -3e-4),
    "camera_yfov": 0.927295218,
}


def optics_plane(size, cells):
    return {"name": "far_field", "center": [0.0, 0.0, OPTICS["plane_z"]], "normal": [0.0, 0.0, -1.0],
            "up": [0.0, 1.0, 0.0], "size": list(size), "cells": list(cells), "hemisphere": True}


def slit_screen(gaps):
    """Screen boxes between the gaps [(x0, x1), ...] (sorted), each outer
    box 1 cm wide, all 1 cm tall and 1 um thick, centred on z = 0.  Each
    box's faces are cut at x = +-refine and y = +-refine (where those fall
    inside it), so that the triangles near the slits are at most a few
    footprints across instead of 1 cm: the geometry is the same, and
    building a lobe there costs about 20 times less (measured)."""
    O = OPTICS
    hy, hz, r = O["screen_box"] / 2.0, O["thickness"] / 2.0, O["slit_refine"]
    edges = [gaps[0][0] - O["screen_box"]] + [x for g in gaps for x in g] + [gaps[-1][1] + O["screen_box"]]
    boxes = []
    for i in range(0, len(edges), 2):
        x0, x1 = edges[i], edges[i + 1]
        xs = [x0] + [x for x in (-r, r) if x0 < x < x1] + [x1]
        boxes.append(grid_box(xs, [-hy, -r, r, hy], [-hz, hz]))
    return merge_solids(*boxes)


def build_optics(name, solid, plane, spp) -> GltfBuilder:
    O = OPTICS
    b = GltfBuilder()
    screen = diffracting_material(b, "screen", 0.05)
    mesh = add_solid_checked(b, "screen", solid, screen)
    sun = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": 1.0, "name": "plane_wave",
                       "type": "directional"})
    cam = b.add_camera("camera", O["camera_yfov"], 1.0, 1e-6)
    nodes = [
        b.add_node("screen", mesh=mesh),
        # rotation by pi about +Y: the light's -Z (its direction of travel) -> world +Z
        b.add_node("plane_wave", light=sun, translation=(0.0, 0.0, -1e-3),
                   rotation=quat_axis_angle((0, 1, 0), math.pi)),
        b.add_node("camera", camera=cam, translation=O["camera_position"],
                   rotation=look_at_quat(O["camera_position"], (0.0, 0.0, 0.0))),
    ]
    b.add_scene(name, nodes, extras={"fsdiff": {
        "irradiance_planes": [plane], "light_units": "radiometric", "max_depth": 2,
        "resolution": [256, 256], "spp": spp, "wavelength": O["wavelength"]}})
    return b


def build_slit() -> GltfBuilder:
    h = OPTICS["slit_width"] / 2.0
    return build_optics("slit", slit_screen([(-h, h)]), optics_plane((0.01, 0.0005), (200, 1)),
                        SPP_SLIT)


def build_double_slit() -> GltfBuilder:
    h, c = OPTICS["double_slit_width"] / 2.0, OPTICS["slit_separation"] / 2.0
    return build_optics("double_slit", slit_screen([(-c - h, -c + h), (c - h, c + h)]),
                        optics_plane((0.01, 0.0005), (200, 1)), SPP_SLIT)


def build_star_aperture() -> GltfBuilder:
    O = OPTICS
    solid = star_plate(O["star_plate"] / 2.0, O["star_inner_square"] / 2.0, O["thickness"], 5,
                       O["star_r_out"], O["star_r_in"])
    return build_optics("star_aperture", solid, optics_plane((0.02, 0.02), (128, 128)), SPP_STAR)


SPP_SLIT = 1048576
SPP_STAR = 4096


def generate(out: Path) -> list[Path]:
    """Write every scene file into `out`; returns the paths written."""
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def put(name, data: bytes):
        p = out / name
        p.write_bytes(data)
        written.append(p)

    cb = build_cornell()
    doc, binary = cb.build("cornell_box.bin")
    put("cornell_box.gltf", gltf_text(doc))
    put("cornell_box.bin", binary)
    glb_doc, glb_bin = cb.build(None)
    assert glb_bin == binary
    put("cornell_box.glb", glb_bytes(glb_doc, glb_bin))

    room = build_room()
    doc, binary = room.build("point_light_room.bin")
    put("point_light_room.gltf", gltf_text(doc))
    put("point_light_room.bin", binary)

    for name, build in (("radio_building", build_radio_building), ("slit", build_slit),
                        ("double_slit", build_double_slit), ("star_aperture", build_star_aperture)):
        doc, binary = build().build(name + ".bin")
        put(name + ".gltf", gltf_text(doc))
        put(name + ".bin", binary)
    return written


# --------------------------------------------------------------------------
# reading and validating (used by --check and tools/make_bad_inputs.py)

class Report:
    def __init__(self):
        self.problems: list[str] = []    # "category: message"
        self.warnings: list[str] = []
        self.stats: dict[str, int] = {"triangles": 0, "degenerate": 0, "mesh_nodes": 0,
                                      "non_indexed_primitives": 0, "closed_primitives": 0}

    def bad(self, category, msg):
        self.problems.append("%s: %s" % (category, msg))


def parse_glb(data: bytes, rep: Report):
    """Returns (json_doc, bin_chunk or None) or (None, None) after a problem."""
    if len(data) < 12 or data[:4] != GLB_MAGIC:
        rep.bad("glb", "no glTF magic in the first 4 bytes")
        return None, None
    _, version, total = struct.unpack_from("<4sII", data, 0)
    if version != 2:
        rep.bad("glb", "container version %d, expected 2" % version)
        return None, None
    if total != len(data):
        rep.bad("glb", "header says %d bytes, file has %d (truncated or padded)" % (total, len(data)))
        return None, None
    pos, chunks = 12, []
    while pos < total:
        if pos + 8 > total:
            rep.bad("glb", "chunk header runs past end of file at byte %d" % pos)
            return None, None
        clen, ctype = struct.unpack_from("<II", data, pos)
        if clen % 4:
            rep.bad("glb", "chunk at byte %d has length %d, not a multiple of 4" % (pos, clen))
            return None, None
        if pos + 8 + clen > total:
            rep.bad("glb", "chunk at byte %d runs past end of file" % pos)
            return None, None
        chunks.append((ctype, data[pos + 8:pos + 8 + clen]))
        pos += 8 + clen
    if not chunks or chunks[0][0] != GLB_JSON:
        rep.bad("glb", "first chunk is not JSON")
        return None, None
    if len(chunks) > 1 and chunks[1][0] != GLB_BIN:
        rep.bad("glb", "second chunk is not BIN")
        return None, None
    if sum(1 for t, _ in chunks if t == GLB_BIN) > 1:
        rep.bad("glb", "more than one BIN chunk")
        return None, None
    js = chunks[0][1]
    if js.rstrip(b" ") != js.rstrip(b" \t\r\n") or b"\0" in js:
        rep.bad("glb", "JSON chunk not padded with spaces")
    try:
        doc = json.loads(js.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        rep.bad("json", "JSON chunk: %s" % e)
        return None, None
    return doc, (chunks[1][1] if len(chunks) > 1 else None)


def read_gltf(path: Path):
    """Reads a .gltf or .glb with its buffers.  Returns (doc, buffers, report);
    doc is None when the file could not be parsed at all; buffers[i] is None
    when buffer i could not be loaded (the problem is in the report)."""
    rep = Report()
    path = Path(path)
    data = path.read_bytes()
    glb_bin = None
    if path.suffix.lower() == ".glb":
        doc, glb_bin = parse_glb(data, rep)
        if doc is None:
            return None, [], rep
    else:
        try:
            doc = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            rep.bad("json", "not JSON: %s" % e)
            return None, [], rep
    if not isinstance(doc, dict):
        rep.bad("json", "top level is not an object")
        return None, [], rep
    buffers = []
    for i, buf in enumerate(doc.get("buffers", [])):
        want = buf.get("byteLength", 0)
        uri = buf.get("uri")
        if uri is None:
            if i != 0 or glb_bin is None:
                rep.bad("buffer", "buffer %d has no uri and there is no GLB BIN chunk" % i)
                buffers.append(None)
                continue
            raw = glb_bin
            if not (want <= len(raw) <= want + 3):
                rep.bad("glb", "BIN chunk is %d bytes for buffer.byteLength %d" % (len(raw), want))
                buffers.append(None)
                continue
        elif uri.startswith("data:"):
            try:
                raw = base64.b64decode(uri.split(",", 1)[1], validate=True)
            except (ValueError, IndexError) as e:
                rep.bad("buffer", "buffer %d: bad data URI: %s" % (i, e))
                buffers.append(None)
                continue
        else:
            f = path.parent / uri
            if not f.is_file():
                rep.bad("buffer", "buffer %d: file %s does not exist" % (i, uri))
                buffers.append(None)
                continue
            raw = f.read_bytes()
        if len(raw) < want:
            rep.bad("buffer", "buffer %d (%s) has %d bytes, byteLength is %d"
                    % (i, uri or "GLB BIN", len(raw), want))
            buffers.append(None)
            continue
        buffers.append(raw[:want])
    return doc, buffers, rep


def _read_accessor(doc, buffers, ai, rep: Report, what: str):
    """Returns a list of tuples, or None (problem reported or buffer missing)."""
    acc = doc["accessors"][ai]
    comp, type_, count = acc["componentType"], acc["type"], acc["count"]
    ncomp, csize = TYPE_COUNT[type_], COMPONENT_SIZE[comp]
    elem = ncomp * csize
    view = doc["bufferViews"][acc["bufferView"]]
    bi = view["buffer"]
    buf_len = doc["buffers"][bi]["byteLength"]
    voff, vlen = view.get("byteOffset", 0), view["byteLength"]
    aoff = acc.get("byteOffset", 0)
    stride = view.get("byteStride", elem)
    if voff + vlen > buf_len:
        rep.bad("accessor", "bufferView %d runs past buffer %d" % (acc["bufferView"], bi))
        return None
    if (voff + aoff) % csize or stride % csize:
        rep.bad("accessor", "accessor %d (%s) is not aligned to its component size" % (ai, what))
        return None
    if count and aoff + stride * (count - 1) + elem > vlen:
        rep.bad("accessor", "accessor %d (%s): %d elements of stride %d from offset %d need %d bytes, "
                "bufferView %d has %d" % (ai, what, count, stride, aoff,
                                          aoff + stride * (count - 1) + elem, acc["bufferView"], vlen))
        return None
    data = buffers[bi] if bi < len(buffers) else None
    if data is None:
        return None
    fmt = "<%d%s" % (ncomp, COMPONENT_FMT[comp])
    base = voff + aoff
    return [struct.unpack_from(fmt, data, base + k * stride) for k in range(count)]


def _world_matrices(doc, roots):
    """node index -> 4x4 world matrix (row-major nested lists)."""
    def trs(n):
        if "matrix" in n:
            m = n["matrix"]  # column-major
            return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
        t = n.get("translation", [0, 0, 0])
        x, y, z, w = n.get("rotation", [0, 0, 0, 1])
        s = n.get("scale", [1, 1, 1])
        rot = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
               [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
               [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
        return [[rot[r][0] * s[0], rot[r][1] * s[1], rot[r][2] * s[2], t[r]] for r in range(3)] + \
               [[0, 0, 0, 1]]

    def mul(a, b):
        return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]

    out = {}
    ident = [[1 if r == c else 0 for c in range(4)] for r in range(4)]
    stack = [(r, ident) for r in reversed(roots)]
    while stack:
        ni, parent = stack.pop()
        if ni in out:
            continue
        node = doc["nodes"][ni]
        m = mul(parent, trs(node))
        out[ni] = m
        for c in reversed(node.get("children", [])):
            stack.append((c, m))
    return out


def xform_point(m, p):
    return tuple(m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3] for r in range(3))


def xform_dir(m, d):
    return tuple(m[r][0] * d[0] + m[r][1] * d[1] + m[r][2] * d[2] for r in range(3))


def _collect_extensions(obj, found: set):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k == "extensions" and isinstance(v, dict):
                found.update(v)
            _collect_extensions(v, found)
    elif isinstance(obj, list):
        for v in obj:
            _collect_extensions(v, found)


def _check_scene_extras(extras, rep: Report, where: str):
    if not isinstance(extras, dict) or "fsdiff" not in extras:
        return
    fs = extras["fsdiff"]
    if not isinstance(fs, dict):
        rep.bad("extras", "%s.extras.fsdiff is not an object" % where)
        return
    for k in sorted(fs):
        v = fs[k]
        if k not in SCENE_EXTRAS_KEYS:
            rep.bad("extras", "%s.extras.fsdiff: unknown key %r" % (where, k))
        elif k in ("spp", "max_depth"):
            if not isinstance(v, int) or isinstance(v, bool):
                rep.bad("extras", "%s.extras.fsdiff.%s must be an integer, got %r" % (where, k, v))
            elif v < 1:
                rep.bad("extras", "%s.extras.fsdiff.%s must be >= 1, got %d" % (where, k, v))
        elif k == "light_units":
            if v not in ("photometric", "radiometric"):
                rep.bad("extras", "%s.extras.fsdiff.light_units must be photometric or radiometric" % where)
        elif k == "resolution":
            if not (isinstance(v, list) and len(v) == 2 and
                    all(isinstance(x, int) and not isinstance(x, bool) and x >= 1 for x in v)):
                rep.bad("extras", "%s.extras.fsdiff.resolution must be [width, height] >= 1" % where)
        elif k == "background":
            if not (isinstance(v, list) and len(v) == 3 and all(_is_number(x) and x >= 0 for x in v)):
                rep.bad("extras", "%s.extras.fsdiff.background must be 3 numbers >= 0" % where)
        elif k in SCENE_EXTRAS_NUMBERS:
            lo, lo_incl, hi = SCENE_EXTRAS_NUMBERS[k]
            if not (_is_number(v) and (v >= lo if lo_incl else v > lo) and v <= hi):
                rep.bad("extras", "%s.extras.fsdiff.%s must be a number in %s%g, %g], got %r"
                        % (where, k, "[" if lo_incl else "(", lo, hi, v))
        elif k in SCENE_EXTRAS_INTS:
            lo, hi = SCENE_EXTRAS_INTS[k]
            if not (isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi):
                rep.bad("extras", "%s.extras.fsdiff.%s must be an integer in [%d, %d], got %r"
                        % (where, k, lo, hi, v))
        elif k == "irradiance_planes":
            _check_irradiance_planes(v, rep, "%s.extras.fsdiff.irradiance_planes" % where)
    if "wavelength" in fs and "frequency" in fs:
        rep.bad("extras", "%s.extras.fsdiff: give wavelength or frequency, not both" % where)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_vec(v, n) -> bool:
    return isinstance(v, list) and len(v) == n and all(_is_number(x) for x in v)


def _check_irradiance_planes(planes, rep: Report, where: str):
    if not isinstance(planes, list):
        rep.bad("extras", "%s must be an array of objects" % where)
        return
    names = set()
    for i, pl in enumerate(planes):
        at = "%s[%d]" % (where, i)
        if not isinstance(pl, dict):
            rep.bad("extras", "%s is not an object" % at)
            continue
        for k in sorted(pl):
            if k not in IRRADIANCE_PLANE_KEYS:
                rep.bad("extras", "%s: unknown key %r" % (at, k))
        for k in IRRADIANCE_PLANE_KEYS:
            if k not in ("hemisphere", "light_tracing") and k not in pl:
                rep.bad("extras", "%s.%s missing" % (at, k))
        name = pl.get("name")
        if "name" in pl:
            if not isinstance(name, str) or not name:
                rep.bad("extras", "%s.name must be a non-empty string" % at)
            elif name in names:
                rep.bad("extras", "%s.name: a second irradiance plane named %r" % (at, name))
            else:
                names.add(name)
        for k in ("center", "normal", "up"):
            if k in pl and not _is_vec(pl[k], 3):
                rep.bad("extras", "%s.%s must be 3 numbers" % (at, k))
        if _is_vec(pl.get("normal"), 3) and _is_vec(pl.get("up"), 3):
            n, u = pl["normal"], pl["up"]
            if not length(n) > 0:
                rep.bad("extras", "%s.normal must not be zero" % at)
            elif not length(cross(n, u)) > 1e-6 * length(n) * length(u):
                rep.bad("extras", "%s.up must not be parallel to normal" % at)
        if "size" in pl and not (_is_vec(pl["size"], 2) and all(x > 0 for x in pl["size"])):
            rep.bad("extras", "%s.size must be 2 numbers > 0" % at)
        if "cells" in pl:
            c = pl["cells"]
            if not (isinstance(c, list) and len(c) == 2 and
                    all(isinstance(x, int) and not isinstance(x, bool) and 1 <= x <= 32768 for x in c)):
                rep.bad("extras", "%s.cells must be 2 integers in [1, 32768]" % at)
        for flag in ("hemisphere", "light_tracing"):
            if flag in pl and not isinstance(pl[flag], bool):
                rep.bad("extras", "%s.%s must be a boolean" % (at, flag))


def closed_mesh_problems(positions, indices) -> list[str]:
    """Problems that keep a triangle mesh from being a closed, consistently
    wound, outward-facing solid.  Vertices are welded by exact (float32)
    position, +0 and -0 alike; then every undirected edge must be used by
    exactly two triangles, once in each direction, no triangle may repeat a
    welded vertex, and the signed volume (divergence theorem) must be > 0."""
    key = [tuple(f32(c) + 0.0 for c in p) for p in positions]
    weld: dict[tuple, int] = {}
    wid = [weld.setdefault(k, len(weld)) for k in key]
    problems = []
    directed: dict[tuple[int, int], int] = {}
    volume = 0.0
    for t in range(0, len(indices), 3):
        a, b, c = (wid[indices[t]], wid[indices[t + 1]], wid[indices[t + 2]])
        if len({a, b, c}) < 3:
            problems.append("triangle %d repeats a welded vertex" % (t // 3))
            continue
        for u, v in ((a, b), (b, c), (c, a)):
            directed[(u, v)] = directed.get((u, v), 0) + 1
        pa, pb, pc = key[indices[t]], key[indices[t + 1]], key[indices[t + 2]]
        volume += dot(pa, cross(pb, pc)) / 6.0
    bad_edges = []
    for (u, v), n in sorted(directed.items()):
        back = directed.get((v, u), 0)
        if n != 1 or back != 1:
            bad_edges.append((u, v, n, back))
    if bad_edges:
        u, v, n, back = bad_edges[0]
        problems.append("%d directed edges not matched by exactly one opposite edge, e.g. "
                        "%r -> %r used %d times, %d times backwards"
                        % (len(bad_edges), list(_first_key(weld, u)), list(_first_key(weld, v)), n, back))
    if not volume > 0:
        problems.append("signed volume %g is not positive (faces wound inwards?)" % volume)
    return problems


def _first_key(weld: dict, wanted: int):
    for k, i in weld.items():
        if i == wanted:
            return k
    return None


def validate(doc, buffers, rep: Report) -> Report:
    """Checks the parts of glTF 2.0 that fsdiff relies on.  Degenerate
    triangles are warnings; everything else wrong is a problem."""
    if doc.get("asset", {}).get("version") != "2.0":
        rep.bad("asset", "asset.version is not \"2.0\"")
    used = set(doc.get("extensionsUsed", []))
    required = doc.get("extensionsRequired", [])
    for e in required:
        if e not in used:
            rep.bad("extension", "%s is required but not in extensionsUsed" % e)
        if e not in SUPPORTED_EXTENSIONS:
            rep.bad("extension", "required extension %s is not supported" % e)
    found: set = set()
    _collect_extensions(doc, found)
    for e in sorted(found - used):
        rep.bad("extension", "%s used but not declared in extensionsUsed" % e)

    for bi, view in enumerate(doc.get("bufferViews", [])):
        b = doc["buffers"][view["buffer"]]
        if view.get("byteOffset", 0) + view["byteLength"] > b["byteLength"]:
            rep.bad("bufferView", "bufferView %d runs past buffer %d" % (bi, view["buffer"]))
        st = view.get("byteStride")
        if st is not None and not (4 <= st <= 252 and st % 4 == 0):
            rep.bad("bufferView", "bufferView %d byteStride %d invalid" % (bi, st))

    for mi, mat in enumerate(doc.get("materials", [])):
        ex = mat.get("extras")
        if isinstance(ex, dict) and "fsdiff" in ex:
            fs = ex["fsdiff"]
            keys = sorted(fs) if isinstance(fs, dict) else ["<not an object>"]
            for k in keys:
                if k not in MATERIAL_EXTRAS_KEYS:
                    rep.bad("extras", "materials[%d] (%s).extras.fsdiff: unknown key %r"
                            % (mi, mat.get("name", ""), k))
                elif not isinstance(fs[k], bool):
                    rep.bad("extras", "materials[%d] (%s).extras.fsdiff.%s must be a boolean"
                            % (mi, mat.get("name", ""), k))
        ext = mat.get("extensions", {})
        t = ext.get("KHR_materials_transmission", {}).get("transmissionFactor")
        if t is not None and not 0 <= t <= 1:
            rep.bad("material", "materials[%d] transmissionFactor out of [0,1]" % mi)
        ior = ext.get("KHR_materials_ior", {}).get("ior")
        if ior is not None and not (ior == 0 or ior >= 1):
            rep.bad("material", "materials[%d] ior < 1" % mi)

    for li, light in enumerate(doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])):
        if light.get("type") == "spot":
            sp = light.get("spot", {})
            inner, outer = sp.get("innerConeAngle", 0.0), sp.get("outerConeAngle", math.pi / 4)
            if not (0 <= inner < outer <= math.pi / 2):
                rep.bad("light", "light %d: need 0 <= inner < outer <= pi/2" % li)

    for ni, node in enumerate(doc.get("nodes", [])):
        q = node.get("rotation")
        if q is not None and abs(sum(v * v for v in q) - 1.0) > 1e-6:
            rep.bad("node", "node %d rotation is not a unit quaternion" % ni)

    scenes = doc.get("scenes", [])
    si = doc.get("scene", 0)
    if not scenes or si >= len(scenes):
        rep.bad("scene", "no scene %d" % si)
        return rep
    for k, sc in enumerate(scenes):
        _check_scene_extras(sc.get("extras"), rep, "scenes[%d]" % k)
    roots = scenes[si].get("nodes", [])
    world = _world_matrices(doc, roots)
    mesh_nodes = [ni for ni in world if "mesh" in doc["nodes"][ni]]
    rep.stats["mesh_nodes"] = len(mesh_nodes)
    if not mesh_nodes:
        rep.bad("scene", "scene %d (%s) has no mesh nodes: nothing to render"
                % (si, scenes[si].get("name", "")))

    for mi, mesh in enumerate(doc.get("meshes", [])):
        for pi, prim in enumerate(mesh["primitives"]):
            where = "meshes[%d] (%s) primitive %d" % (mi, mesh.get("name", ""), pi)
            mode = prim.get("mode", MODE_TRIANGLES)
            if mode != MODE_TRIANGLES:
                rep.bad("mode", "%s has mode %d (%s); only TRIANGLES (4) is supported"
                        % (where, mode, MODE_NAMES.get(mode, "?")))
                continue
            attrs = prim["attributes"]
            pa = doc["accessors"][attrs["POSITION"]]
            if pa["componentType"] != FLOAT or pa["type"] != "VEC3":
                rep.bad("accessor", "%s POSITION is not FLOAT VEC3" % where)
                continue
            counts = {doc["accessors"][a]["count"] for a in attrs.values()}
            if len(counts) != 1:
                rep.bad("accessor", "%s attributes have different counts" % where)
            pos = _read_accessor(doc, buffers, attrs["POSITION"], rep, where + " POSITION")
            nrm = None
            if "NORMAL" in attrs:
                nrm = _read_accessor(doc, buffers, attrs["NORMAL"], rep, where + " NORMAL")
            idx = None
            if "indices" in prim:
                ia = doc["accessors"][prim["indices"]]
                if ia["componentType"] not in (UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT) \
                        or ia["type"] != "SCALAR":
                    rep.bad("accessor", "%s indices are not unsigned SCALAR" % where)
                    continue
                idx = _read_accessor(doc, buffers, prim["indices"], rep, where + " indices")
                if idx is None:
                    continue
                idx = [i[0] for i in idx]
            else:
                rep.stats["non_indexed_primitives"] += 1
            if pos is None:
                continue
            bad_pos = [(k, c) for k, p in enumerate(pos) for c in range(3) if not math.isfinite(p[c])]
            if bad_pos:
                k, c = bad_pos[0]
                rep.bad("position", "%s POSITION accessor %d: vertex %d component %d is %r (%d non-finite)"
                        % (where, attrs["POSITION"], k, c, pos[k][c], len(bad_pos)))
            else:
                lo = [min(p[c] for p in pos) for c in range(3)]
                hi = [max(p[c] for p in pos) for c in range(3)]
                if pa.get("min") != lo or pa.get("max") != hi:
                    rep.bad("accessor", "%s POSITION min/max %r/%r do not match data %r/%r"
                            % (where, pa.get("min"), pa.get("max"), lo, hi))
            if nrm is not None:
                for k, n in enumerate(nrm):
                    if not math.isfinite(sum(n)) or abs(length(n) - 1.0) > 1e-3:
                        rep.bad("accessor", "%s NORMAL %d is not unit length" % (where, k))
                        break
            if idx is None:
                if len(pos) % 3:
                    rep.bad("accessor", "%s: %d vertices is not a multiple of 3" % (where, len(pos)))
                    continue
                idx = list(range(len(pos)))
            elif len(idx) % 3:
                rep.bad("accessor", "%s: %d indices is not a multiple of 3" % (where, len(idx)))
                continue
            oob = [i for i in idx if i >= len(pos)]
            if oob:
                rep.bad("index", "%s: index %d >= vertex count %d" % (where, oob[0], len(pos)))
                continue
            if _diffracts(doc, prim):
                rep.stats["closed_primitives"] += 1
                for e in closed_mesh_problems(pos, idx):
                    rep.bad("closed", "%s (diffracting): %s" % (where, e))
            for t in range(0, len(idx), 3):
                a, b_, c = (pos[idx[t]], pos[idx[t + 1]], pos[idx[t + 2]])
                if not all(math.isfinite(v) for p in (a, b_, c) for v in p):
                    continue
                fn = cross(sub(b_, a), sub(c, a))
                scale = max(dot(sub(b_, a), sub(b_, a)), dot(sub(c, a), sub(c, a)), 1e-30)
                if length(fn) <= 1e-10 * scale:
                    rep.stats["degenerate"] += 1
                    rep.warnings.append("%s: triangle %d (%d,%d,%d) has zero area"
                                        % (where, t // 3, idx[t], idx[t + 1], idx[t + 2]))
                    continue
                rep.stats["triangles"] += 1
                if nrm is not None:
                    for v in (idx[t], idx[t + 1], idx[t + 2]):
                        if dot(fn, nrm[v]) <= 0:
                            rep.bad("winding", "%s triangle %d: winding disagrees with NORMAL"
                                    % (where, t // 3))
                            break
    return rep


def _diffracts(doc, prim) -> bool:
    mi = prim.get("material")
    if mi is None:
        return False
    fs = doc["materials"][mi].get("extras", {}).get("fsdiff", {})
    return isinstance(fs, dict) and fs.get("diffraction") is True


def check_file(path: Path) -> Report:
    doc, buffers, rep = read_gltf(path)
    if doc is not None:
        try:
            validate(doc, buffers, rep)
        except (KeyError, IndexError, TypeError) as e:
            rep.bad("structure", "malformed glTF structure: %r" % (e,))
    return rep


def placements(path: Path) -> list[str]:
    """World-space camera and light placements, one line each."""
    doc, buffers, _ = read_gltf(path)
    roots = doc["scenes"][doc.get("scene", 0)].get("nodes", [])
    world = _world_matrices(doc, roots)
    lights = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    lines = []
    for ni in sorted(world):
        node, m = doc["nodes"][ni], world[ni]
        p = xform_point(m, (0, 0, 0))
        fwd = normalize(xform_dir(m, (0, 0, -1)))
        up = normalize(xform_dir(m, (0, 1, 0)))
        fmt = lambda v: "(%s)" % ", ".join("%.4f" % (round(x, 4) + 0.0) for x in v)
        if "camera" in node:
            cam = doc["cameras"][node["camera"]]
            lines.append("camera %r at %s looking %s up %s %s" % (node["name"], fmt(p), fmt(fwd),
                                                                  fmt(up), json.dumps(cam["perspective"],
                                                                                      sort_keys=True)))
        li = node.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
        if li is not None:
            L = lights[li]
            extra = " direction %s" % fmt(fwd) if L["type"] != "point" else ""
            lines.append("%s light %r at %s%s %s" % (L["type"], L.get("name", ""), fmt(p), extra,
                                                     json.dumps({k: v for k, v in L.items()
                                                                 if k not in ("name", "type")},
                                                                sort_keys=True)))
        mesh = node.get("mesh")
        if mesh is not None:
            for prim in doc["meshes"][mesh]["primitives"]:
                mat = doc["materials"][prim["material"]]
                if "emissiveFactor" in mat:
                    acc = doc["accessors"][prim["attributes"]["POSITION"]]
                    lo, hi = xform_point(m, acc["min"]), xform_point(m, acc["max"])
                    strength = mat.get("extensions", {}).get("KHR_materials_emissive_strength",
                                                              {}).get("emissiveStrength", 1.0)
                    L = [strength * e for e in mat["emissiveFactor"]]
                    lines.append("emitter %r spans %s..%s radiance %s W m^-2 sr^-1"
                                 % (node["name"], fmt(lo), fmt(hi), fmt(L)))
    return lines


def glb_matches_gltf(glb: Path, gltf: Path) -> list[str]:
    """The GLB's JSON equals the .gltf's JSON minus buffers[0].uri, and its
    BIN chunk holds the .bin bytes."""
    errs = []
    rep = Report()
    gdoc, gbin = parse_glb(glb.read_bytes(), rep)
    errs += rep.problems
    if gdoc is None:
        return errs
    tdoc = json.loads(gltf.read_text())
    bin_file = (gltf.parent / tdoc["buffers"][0].pop("uri")).read_bytes()
    if gdoc != tdoc:
        errs.append("%s JSON differs from %s" % (glb.name, gltf.name))
    if gbin is None or gbin[:len(bin_file)] != bin_file or any(gbin[len(bin_file):]):
        errs.append("%s BIN chunk differs from the .bin of %s" % (glb.name, gltf.name))
    return errs


def run_check(ref: Path) -> int:
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        fresh = generate(Path(tmp))
        names = sorted(p.name for p in fresh)
        again = generate(Path(tmp) / "again")
        for p in again:
            if p.read_bytes() != (Path(tmp) / p.name).read_bytes():
                failures.append("%s: two runs gave different bytes" % p.name)
        for name in names:
            committed = ref / name
            if not committed.is_file():
                failures.append("%s: missing in %s" % (name, ref))
            elif committed.read_bytes() != (Path(tmp) / name).read_bytes():
                failures.append("%s: differs from a fresh generation" % name)
    for name in names:
        p = ref / name
        if p.suffix in (".gltf", ".glb") and p.is_file():
            rep = check_file(p)
            failures += ["%s: %s" % (name, e) for e in rep.problems]
            failures += ["%s: warning: %s" % (name, w) for w in rep.warnings]
            print("%-24s ok=%s triangles=%d mesh_nodes=%d non_indexed=%d closed=%d"
                  % (name, not rep.problems, rep.stats["triangles"], rep.stats["mesh_nodes"],
                     rep.stats["non_indexed_primitives"], rep.stats["closed_primitives"]))
    if (ref / "cornell_box.glb").is_file() and (ref / "cornell_box.gltf").is_file():
        failures += glb_matches_gltf(ref / "cornell_box.glb", ref / "cornell_box.gltf")
    room = ref / "point_light_room.gltf"
    if room.is_file():
        rep = check_file(room)
        if rep.stats["non_indexed_primitives"] < 1:
            failures.append("point_light_room.gltf: no non-indexed primitive")
    for f in failures:
        print("FAIL", f)
    print("check: %s" % ("FAILED" if failures else "all files match and validate"))
    return 1 if failures else 0


def main(argv=None) -> int:
    repo = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=repo / "scenes", help="output directory (default scenes/)")
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temp dir, compare with --out byte for byte, validate")
    ap.add_argument("--summary", action="store_true", help="print camera/light placements of --out")
    args = ap.parse_args(argv)
    if args.check:
        return run_check(args.out)
    if args.summary:
        for name in ("cornell_box.gltf", "point_light_room.gltf", "radio_building.gltf",
                     "slit.gltf", "double_slit.gltf", "star_aperture.gltf"):
            print(name)
            for line in placements(args.out / name):
                print("  " + line)
        return 0
    for p in generate(args.out):
        print("wrote %s (%d bytes)" % (p, p.stat().st_size))
    return 0


if __name__ == "__main__":
    sys.exit(main())
