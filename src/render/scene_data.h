// Everything a loaded scene holds, in the form the renderer uses.
// Built by io/gltf_loader (or directly by C++ code and tests), then
// finalize() creates the area lights, the light sampler and the BVH.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fsdiff/scene.h"
#include "geometry/diffracting_edges.h"
#include "geometry/embree_scene.h"
#include "geometry/footprint_query.h"
#include "geometry/mesh.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/light_sampler.h"
#include "shaders/bsdf.h"

namespace fsdiff::detail {

struct Material {
    std::string name;
    std::unique_ptr<Bsdf> bsdf;
    Spectrum emission{0.0f};    ///< radiance, W m^-2 sr^-1 (emissiveFactor * strength)
    bool double_sided = false;  ///< emission from both sides
    /// extras.fsdiff.diffraction: hits on this material's front faces build a
    /// free-space diffraction lobe (render/diffraction_vertex.h).
    bool diffraction = false;
    /// The shader's Bsdf::reflectance_hint() (set with the shader; tests may
    /// override it): weighs the choice between the lobe and the shader at a
    /// diffracting hit.
    float reflectance_hint = 1.0f;
};

struct SceneData {
    // --- filled by the loader (or by hand)
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<std::unique_ptr<Light>>
        lights;  ///< punctual lights; area lights are added by finalize()
    std::vector<CameraDesc> cameras;
    std::vector<IrradiancePlaneDesc> irradiance_planes;
    Spectrum background{0.0f};  ///< radiance of rays that leave the scene, W m^-2 sr^-1
    SceneRenderDefaults defaults;
    SceneSummary summary;
    std::vector<std::string> input_files;

    // --- derived by finalize()
    /// area_light_of[mesh][triangle]: index into `lights`, or -1.
    std::vector<std::vector<int>> area_light_of;
    LightSampler light_sampler;
    vec3 bounds_min{0.0f}, bounds_max{0.0f};
    EmbreeScene bvh;
    /// Edge adjacency and the footprint query over the meshes whose material
    /// diffracts; null when none does (the plain path tracer).
    std::unique_ptr<FootprintQuery> footprint;
    /// The candidate edges of those meshes, for edge connections.
    std::vector<DiffractingEdge> diffracting_edges;

    float scene_radius() const { return 0.5f * glm::length(bounds_max - bounds_min); }
};

/// Adds one AreaLight per emissive triangle, builds the light sampler and the
/// BVH, and completes the summary. Call once, after all meshes and lights.
void finalize(SceneData& scene);

/// A camera framing the scene's bounding sphere from the +z side, 30 degrees
/// above the horizontal, used when the file has none.
CameraDesc default_camera(const SceneData& scene);

}  // namespace fsdiff::detail
