#include "render/scene_data.h"

#include <chrono>
#include <limits>

namespace fsdiff {

Scene::Scene(std::unique_ptr<detail::SceneData> data) : data_(std::move(data)) {}
Scene::~Scene() = default;
const SceneSummary& Scene::summary() const {
    return data_->summary;
}
const SceneRenderDefaults& Scene::render_defaults() const {
    return data_->defaults;
}
const std::vector<std::string>& Scene::input_files() const {
    return data_->input_files;
}

DiffractionParameters DiffractionParameters::overridden_by(const DiffractionParameters& o) const {
    DiffractionParameters r = *this;
    const auto take = [](auto& dst, const auto& src) {
        if (src)
            dst = src;
    };
    take(r.wavelength_m, o.wavelength_m);
    take(r.sigma_wavelengths, o.sigma_wavelengths);
    take(r.footprint_sigmas, o.footprint_sigmas);
    take(r.max_edge_over_sigma, o.max_edge_over_sigma);
    take(r.max_subdivision_depth, o.max_subdivision_depth);
    take(r.far_field_wavelengths, o.far_field_wavelengths);
    take(r.max_diffractions, o.max_diffractions);
    return r;
}

namespace detail {

void finalize(SceneData& scene) {
    const auto t0 = std::chrono::steady_clock::now();
    scene.area_light_of.assign(scene.meshes.size(), {});
    scene.bounds_min = vec3(std::numeric_limits<float>::infinity());
    scene.bounds_max = vec3(-std::numeric_limits<float>::infinity());
    std::size_t triangles = 0, emissive = 0;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        triangles += mesh.triangles.size();
        for (const vec3& p : mesh.positions) {
            scene.bounds_min = glm::min(scene.bounds_min, p);
            scene.bounds_max = glm::max(scene.bounds_max, p);
        }
        const Material& mat = scene.materials.at(static_cast<std::size_t>(mesh.material));
        if (is_black(mat.emission))
            continue;
        auto& map = scene.area_light_of[m];
        map.assign(mesh.triangles.size(), -1);
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            map[t] = static_cast<int>(scene.lights.size());
            scene.lights.push_back(
                std::make_unique<AreaLight>(mesh.positions[tri.x], mesh.positions[tri.y],
                                            mesh.positions[tri.z], mat.emission, mat.double_sided));
            ++emissive;
        }
    }
    if (triangles == 0)
        scene.bounds_min = scene.bounds_max = vec3(0.0f);

    std::vector<float> powers;
    powers.reserve(scene.lights.size());
    const float radius = std::max(scene.scene_radius(), 1e-3f);
    for (const auto& light : scene.lights)
        powers.push_back(light->power(radius));
    scene.light_sampler = LightSampler(powers);

    scene.bvh.build(scene.meshes);

    std::vector<bool> diffracting(scene.meshes.size(), false);
    std::size_t diffracting_meshes = 0, diffracting_triangles = 0;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m)
        if (scene.materials.at(static_cast<std::size_t>(scene.meshes[m].material)).diffraction) {
            diffracting[m] = true;
            ++diffracting_meshes;
            diffracting_triangles += scene.meshes[m].triangles.size();
        }
    scene.footprint.reset();
    scene.diffracting_edges.clear();
    if (diffracting_meshes > 0) {
        scene.footprint = std::make_unique<FootprintQuery>(scene.bvh, scene.meshes, diffracting);
        scene.diffracting_edges = collect_diffracting_edges(scene.meshes, *scene.footprint);
    }
    scene.summary.diffracting_meshes = diffracting_meshes;
    scene.summary.diffracting_triangles = diffracting_triangles;
    scene.summary.diffracting_materials = 0;
    for (const Material& mat : scene.materials)
        scene.summary.diffracting_materials += mat.diffraction ? 1 : 0;

    scene.summary.meshes = scene.meshes.size();
    scene.summary.triangles = triangles;
    scene.summary.emissive_triangles = emissive;
    scene.summary.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    scene.summary.cameras.clear();
    for (const auto& c : scene.cameras)
        scene.summary.cameras.push_back(c.name);
    scene.summary.irradiance_planes.clear();
    for (const auto& p : scene.irradiance_planes)
        scene.summary.irradiance_planes.push_back(p.name);
}

CameraDesc default_camera(const SceneData& scene) {
    CameraDesc cam;
    cam.name = "default";
    cam.yfov = 0.7f;
    cam.aspect = 4.0f / 3.0f;
    const vec3 center = 0.5f * (scene.bounds_min + scene.bounds_max);
    const float radius = std::max(scene.scene_radius(), 1e-3f);
    // From the front (+z) and 30 degrees above, so that floors and other
    // horizontal surfaces are not seen edge-on; far enough that the bounding
    // sphere fits the vertical field of view.
    const float distance = radius / std::sin(0.5f * cam.yfov);
    const float elevation = kPi / 6.0f;
    const vec3 back(0.0f, std::sin(elevation), std::cos(elevation));  // camera +z axis
    const vec3 right(1.0f, 0.0f, 0.0f);
    const vec3 up = glm::cross(back, right);
    cam.to_world =
        mat4(vec4(right, 0), vec4(up, 0), vec4(back, 0), vec4(center + distance * back, 1));
    return cam;
}

}  // namespace detail
}  // namespace fsdiff
