"""Builds a small scene in Blender and exports it with Blender's own glTF
exporter, so the loader is tested on files written by a real exporter.

    blender --background --factory-startup --python tools/export_blender_scene.py

Writes tests/inputs/exporters/blender_scene.glb and blender_scene.gltf (+ .bin).
(Blender 3.4 from Debian 12: `apt-get install blender`; it is not needed to
build or test fsdiff, only to regenerate these files.)
"""
import math
from pathlib import Path

import bpy

out = Path(__file__).resolve().parent.parent / "tests" / "inputs" / "exporters"
out.mkdir(parents=True, exist_ok=True)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene


def material(name, color, metallic=0.0, roughness=0.5, transmission=0.0):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Transmission"].default_value = transmission
    return m


bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
bpy.context.object.name = "floor"
bpy.context.object.data.materials.append(material("floor", (0.7, 0.7, 0.7)))

bpy.ops.mesh.primitive_monkey_add(size=1.0, location=(0, 0, 0.8), rotation=(0, 0, math.radians(20)))
bpy.context.object.name = "suzanne"
bpy.context.object.data.materials.append(material("copper", (0.95, 0.64, 0.54), metallic=1.0, roughness=0.3))

bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(1.2, 0.5, 0.3))
bpy.context.object.name = "glass_ball"
bpy.context.object.data.materials.append(material("glass", (1, 1, 1), roughness=0.0, transmission=1.0))

bpy.ops.mesh.primitive_cube_add(size=0.5, location=(-1.2, 0.3, 0.25))
bpy.context.object.name = "red_cube"
bpy.context.object.scale = (1.0, 1.0, 1.0)
bpy.context.object.data.materials.append(material("red", (0.8, 0.1, 0.1), roughness=0.8))

bpy.ops.object.light_add(type="POINT", location=(1.5, -1.5, 3.0))
bpy.context.object.data.energy = 200.0
bpy.ops.object.light_add(type="SUN", rotation=(math.radians(40), 0, math.radians(30)))
bpy.context.object.data.energy = 2.0

bpy.ops.object.camera_add(location=(0, -5, 2.5), rotation=(math.radians(70), 0, 0))
bpy.context.object.name = "blender_camera"
scene.camera = bpy.context.object

common = dict(export_lights=True, export_cameras=True, export_apply=True, export_yup=True)
bpy.ops.export_scene.gltf(filepath=str(out / "blender_scene.glb"), export_format="GLB", **common)
bpy.ops.export_scene.gltf(filepath=str(out / "blender_scene.gltf"), export_format="GLTF_SEPARATE", **common)
print("exported to", out)
