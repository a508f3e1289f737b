// A ray's hit as the integrators use it: the surface point with its error
// bounds, the front (CCW) geometric normal, the shading frame, the
// material and the area light, if the triangle emits.
#pragma once

#include "core/frame.h"
#include "geometry/ray_offset.h"
#include "render/scene_data.h"

namespace fsdiff {

struct Interaction {
    SurfacePoint sp;
    vec3 ng;  // unit geometric normal, front side (CCW winding)
    Frame frame;
    const detail::Material* material;
    int area_light;  // index into scene.lights, or -1
};

inline Interaction make_interaction(const detail::SceneData& scene, const RayHit& hit) {
    const Mesh& mesh = scene.meshes[hit.mesh];
    const glm::uvec3 tri = mesh.triangles[hit.triangle];
    Interaction it;
    it.sp = surface_point(mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z],
                          hit.b1, hit.b2);
    it.ng = glm::normalize(mesh.area_normal(hit.triangle));
    it.frame = Frame(it.ng);
    it.material = &scene.materials[static_cast<std::size_t>(mesh.material)];
    const auto& lights = scene.area_light_of[hit.mesh];
    it.area_light = lights.empty() ? -1 : lights[hit.triangle];
    return it;
}

}  // namespace fsdiff
