#!/usr/bin/env python3
"""Write deliberately malformed glTF inputs into tests/inputs/ (reproducibly).

    python3 tools/make_bad_inputs.py             # writes tests/inputs/
    python3 tools/make_bad_inputs.py --out DIR
    python3 tools/make_bad_inputs.py --check     # regenerate in a temp dir,
                                                 # compare byte for byte, and
                                                 # confirm each file has exactly
                                                 # the one defect it should have

Every bad file is derived from valid_small.gltf (one 2 m x 2 m floor quad,
one point light, one camera; buffer in a base64 data: URI) and differs
from it in exactly one way.  tests/inputs/README.md (also written here)
lists each file, its defect and the error the loader must give.

Uses the builder and validator in tools/make_scenes.py.  Python 3.11
standard library only.
"""

from __future__ import annotations

import argparse
import json
import math
import struct
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True  # no tools/__pycache__ from the import below
sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_scenes as ms  # noqa: E402

GENERATOR = "fsdiff tools/make_bad_inputs.py"

# valid_small geometry: floor quad y = 0, x and z in [-1, 1], normal +Y.
QUAD = [(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.0, 0.0, -1.0), (-1.0, 0.0, -1.0)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
SMALL_EXTRAS = {"fsdiff": {"light_units": "radiometric", "max_depth": 4, "resolution": [64, 64], "spp": 4}}
CAMERA_POSITION = (0.0, 2.0, 2.0)    # pitched 45 deg down, looking at the origin
LIGHT_POSITION = (0.0, 1.0, 0.0)     # point light, 10 W/sr

# name -> (defect, what the loader must do / name).  Also the README.
TABLE = [
    ("valid_small.gltf",
     "none: the reference scene (2 m floor quad, 2 triangles, point light 10 W/sr at (0,1,0), "
     "camera at (0,2,2) looking at the origin; buffer in a data: URI)",
     "loads with no warnings: 2 triangles, 1 point light, 1 camera"),
    ("not_gltf.gltf", "plain text, not JSON",
     "Input error naming the file and saying it is not valid JSON (with line/column)"),
    ("not_gltf.glb", "64 pseudo-random bytes, no `glTF` magic",
     "Input error naming the file and saying it is not a GLB (bad magic)"),
    ("truncated.glb", "valid_small as GLB, cut in the middle of its BIN chunk",
     "Input error naming the file and saying it is truncated (header length > file size)"),
    ("missing_buffer.gltf", "buffer 0 uri `missing_buffer.bin` does not exist",
     "Input error naming buffer 0 and the missing file missing_buffer.bin"),
    ("short_buffer.gltf", "short_buffer.bin has half the bytes of buffer.byteLength",
     "Input error naming buffer 0 / short_buffer.bin with its actual and declared byte lengths"),
    ("short_buffer.bin", "the short buffer of short_buffer.gltf (not a scene)", "-"),
    ("index_out_of_range.gltf", "index 7 in a primitive with 4 vertices",
     "Input error naming the mesh/primitive, the index 7 and the vertex count 4"),
    ("nan_position.gltf", "POSITION of vertex 2, component y, is NaN",
     "Input error naming the mesh/primitive (or POSITION accessor), vertex 2 and NaN"),
    ("inf_position.gltf", "POSITION of vertex 2, component y, is +Inf (min/max list the finite values)",
     "Input error naming the mesh/primitive (or POSITION accessor), vertex 2 and inf"),
    ("zero_area.gltf",
     "VALID: the quad's 2 triangles plus 3 zero-area ones (repeated index, two vertices at "
     "one position, three collinear vertices)",
     "loads; warns that 3 zero-area triangles were skipped; summary triangles == 2, "
     "degenerate_skipped == 3"),
    ("empty_scene.gltf", "valid glTF JSON whose scene 0 (`empty`) has no nodes; no meshes at all",
     "Input error naming scene 0 and saying it has no meshes (nothing to render)"),
    ("required_extension.gltf", "extensionsRequired lists KHR_draco_mesh_compression",
     "Input error naming the unsupported required extension KHR_draco_mesh_compression"),
    ("lines_mode.gltf", "the primitive has mode 1 (LINES)",
     "Input error naming the mesh/primitive and mode 1 (LINES); only TRIANGLES (4) is supported"),
    ("accessor_out_of_bounds.gltf",
     "POSITION accessor: count 4 x stride 12 = 48 bytes, its bufferView is 36 bytes",
     "Input error naming the accessor (and its bufferView) and the bytes needed (48) vs available (36)"),
    ("extras_unknown_key.gltf", "scene extras {\"fsdiff\": {\"spp\": 4, \"sppp\": 8}}",
     "Input error naming the unknown key `sppp` in scenes[0].extras.fsdiff (may suggest `spp`)"),
    ("extras_wrong_type.gltf", "scene extras {\"fsdiff\": {\"spp\": \"many\"}}",
     "Input error naming `spp` and saying it must be an integer (got a string)"),
    ("extras_bad_value.gltf", "scene extras {\"fsdiff\": {\"spp\": 0}}",
     "Input error naming `spp` and saying it must be >= 1 (got 0)"),
    ("extras_material_unknown.gltf", "material 0 (`grey`) has extras {\"fsdiff\": {\"colour\": 1}}",
     "Input error naming material 0 `grey` and the unknown key `colour`"),
]

# file -> validator category of its single problem (None: must validate).
EXPECTED = {
    "valid_small.gltf": None, "zero_area.gltf": None,
    "not_gltf.gltf": "json", "not_gltf.glb": "glb", "truncated.glb": "glb",
    "missing_buffer.gltf": "buffer", "short_buffer.gltf": "buffer",
    "index_out_of_range.gltf": "index", "nan_position.gltf": "position",
    "inf_position.gltf": "position", "empty_scene.gltf": "scene",
    "required_extension.gltf": "extension", "lines_mode.gltf": "mode",
    "accessor_out_of_bounds.gltf": "accessor", "extras_unknown_key.gltf": "extras",
    "extras_wrong_type.gltf": "extras", "extras_bad_value.gltf": "extras",
    "extras_material_unknown.gltf": "extras",
}


def small(positions=None, indices=None, mode=None, scene_extras=SMALL_EXTRAS,
          material_extras=None):
    """valid_small with optional changes; returns (doc, buffer bytes),
    the document's buffer has no uri yet."""
    positions = QUAD if positions is None else positions
    indices = QUAD_INDICES if indices is None else indices
    b = ms.GltfBuilder()
    mat = b.add_material("grey", (0.5, 0.5, 0.5), extras=material_extras)
    attrs = {"POSITION": b.add_vec3(positions, True),
             "NORMAL": b.add_vec3([(0.0, 1.0, 0.0)] * len(positions), False)}
    idx = b.add_indices(indices, ms.UNSIGNED_SHORT)
    mesh = b.add_mesh("quad", [(attrs, idx, mat, mode)])
    light = b.add_light({"color": [1.0, 1.0, 1.0], "intensity": 10.0, "name": "point_light",
                         "type": "point"})
    cam = b.add_camera("camera", 0.8, 1.0, 0.01)
    s = math.sqrt(2.0 - math.sqrt(2.0)) / 2.0     # sin(22.5 deg)
    c = math.sqrt(2.0 + math.sqrt(2.0)) / 2.0     # cos(22.5 deg)
    nodes = [b.add_node("quad", mesh=mesh),
             b.add_node("point_light", light=light, translation=LIGHT_POSITION),
             b.add_node("camera", camera=cam, translation=CAMERA_POSITION,
                        rotation=[ms.r9(-s), 0.0, 0.0, ms.r9(c)])]
    b.add_scene("small", nodes, extras=scene_extras)
    doc, data = b.build(None)
    doc["asset"]["generator"] = GENERATOR
    return doc, data


def embedded(doc, data):
    doc["buffers"][0]["uri"] = ms.data_uri(data)
    return ms.gltf_text(doc)


def lcg_bytes(n, seed=12345):
    """Deterministic pseudo-random bytes (64-bit LCG, high byte)."""
    out, x = bytearray(), seed
    for _ in range(n):
        x = (x * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        out.append(x >> 56)
    return bytes(out)


def readme() -> bytes:
    lines = ["# tests/inputs",
             "",
             "Generated by `python3 tools/make_bad_inputs.py` (check: `--check`); do not edit by hand.",
             "Each bad file differs from `valid_small.gltf` in exactly one way. Every error is an",
             "`fsdiff::Error` (Input) with a one-line message that names the file.",
             "",
             "| file | defect | the loader must |",
             "| --- | --- | --- |"]
    for name, defect, expect in TABLE:
        lines.append("| `%s` | %s | %s |" % (name, defect, expect))
    return ("\n".join(lines) + "\n").encode("ascii")


def generate(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def put(name, data: bytes):
        p = out / name
        p.write_bytes(data)
        written.append(p)

    put("valid_small.gltf", embedded(*small()))
    put("not_gltf.gltf", b"This is not a glTF file.\nIt is plain text, not JSON: {scene: oops\n")
    noise = lcg_bytes(64)
    assert noise[:4] != ms.GLB_MAGIC
    put("not_gltf.glb", noise)

    doc, data = small()
    glb = ms.glb_bytes(doc, data)
    json_len = struct.unpack_from("<I", glb, 12)[0]
    bin_start = 12 + 8 + json_len + 8
    put("truncated.glb", glb[:bin_start + len(data) // 2])

    doc, data = small()
    doc["buffers"][0]["uri"] = "missing_buffer.bin"
    put("missing_buffer.gltf", ms.gltf_text(doc))
    if (out / "missing_buffer.bin").exists():
        (out / "missing_buffer.bin").unlink()

    doc, data = small()
    doc["buffers"][0]["uri"] = "short_buffer.bin"
    put("short_buffer.gltf", ms.gltf_text(doc))
    put("short_buffer.bin", data[:len(data) // 2])

    put("index_out_of_range.gltf", embedded(*small(indices=[0, 1, 2, 0, 2, 7])))

    nan_quad = list(QUAD)
    nan_quad[2] = (1.0, math.nan, -1.0)
    put("nan_position.gltf", embedded(*small(positions=nan_quad)))
    inf_quad = list(QUAD)
    inf_quad[2] = (1.0, math.inf, -1.0)
    put("inf_position.gltf", embedded(*small(positions=inf_quad)))

    zq = QUAD + [QUAD[0], (0.0, 0.0, 1.0)]          # v4 = v0's position, v5 = midpoint(v0, v1)
    zi = QUAD_INDICES + [0, 0, 1,                   # repeated index
                         4, 0, 2,                   # two vertices at one position
                         0, 5, 1]                   # collinear
    put("zero_area.gltf", embedded(*small(positions=zq, indices=zi)))

    empty = {"asset": {"generator": GENERATOR, "version": "2.0"},
             "scene": 0, "scenes": [{"name": "empty"}]}
    put("empty_scene.gltf", ms.gltf_text(empty))

    doc, data = small()
    doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    doc["extensionsUsed"] = sorted(doc["extensionsUsed"] + ["KHR_draco_mesh_compression"])
    put("required_extension.gltf", embedded(doc, data))

    put("lines_mode.gltf", embedded(*small(mode=1)))

    doc, data = small()
    pos_view = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]["bufferView"]
    assert doc["bufferViews"][pos_view]["byteLength"] == 48
    doc["bufferViews"][pos_view]["byteLength"] = 36
    put("accessor_out_of_bounds.gltf", embedded(doc, data))

    put("extras_unknown_key.gltf", embedded(*small(scene_extras={"fsdiff": {"spp": 4, "sppp": 8}})))
    put("extras_wrong_type.gltf", embedded(*small(scene_extras={"fsdiff": {"spp": "many"}})))
    put("extras_bad_value.gltf", embedded(*small(scene_extras={"fsdiff": {"spp": 0}})))
    put("extras_material_unknown.gltf", embedded(*small(material_extras={"fsdiff": {"colour": 1}})))

    put("README.md", readme())
    assert sorted(p.name for p in written) == sorted([t[0] for t in TABLE] + ["README.md"])
    return written


def verify(ref: Path) -> list[str]:
    """Each file has exactly the one defect it should have."""
    failures = []
    for name, category in sorted(EXPECTED.items()):
        rep = ms.check_file(ref / name)
        cats = [p.split(":", 1)[0] for p in rep.problems]
        if category is None:
            ok = not rep.problems
            if name == "zero_area.gltf":
                ok = ok and rep.stats["degenerate"] == 3 and rep.stats["triangles"] == 2
            else:
                ok = ok and not rep.warnings
        else:
            ok = cats == [category]
        print("%-30s %s  %s" % (name, "ok  " if ok else "FAIL",
                                "; ".join(rep.problems) or
                                ("%d warnings" % len(rep.warnings) if rep.warnings else "valid")))
        if not ok:
            failures.append("%s: expected %s, got %r / %d warnings"
                            % (name, category or "no problem", rep.problems, len(rep.warnings)))
    if (ref / "missing_buffer.bin").exists():
        failures.append("missing_buffer.bin exists")
    # valid JSON everywhere it should be
    for p in sorted(ref.glob("*.gltf")):
        if p.name != "not_gltf.gltf":
            try:
                json.loads(p.read_text())
            except ValueError as e:
                failures.append("%s: not JSON: %s" % (p.name, e))
    return failures


def run_check(ref: Path) -> int:
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        fresh = generate(Path(tmp))
        for p in fresh:
            committed = ref / p.name
            if not committed.is_file():
                failures.append("%s: missing in %s" % (p.name, ref))
            elif committed.read_bytes() != p.read_bytes():
                failures.append("%s: differs from a fresh generation" % p.name)
    failures += verify(ref)
    for f in failures:
        print("FAIL", f)
    print("check: %s" % ("FAILED" if failures else "all files match; each has exactly its defect"))
    return 1 if failures else 0


def main(argv=None) -> int:
    repo = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=repo / "tests" / "inputs",
                    help="output directory (default tests/inputs/)")
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temp dir, compare with --out byte for byte, verify defects")
    args = ap.parse_args(argv)
    if args.check:
        return run_check(args.out)
    for p in generate(args.out):
        print("wrote %s (%d bytes)" % (p, p.stat().st_size))
    return 0


if __name__ == "__main__":
    sys.exit(main())
