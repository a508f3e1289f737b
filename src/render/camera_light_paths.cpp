#include "render/camera_light_paths.h"

#include <algorithm>
#include <cmath>

#include "geometry/ray_offset.h"
#include "render/diffraction_vertex.h"
#include "render/interaction.h"
#include "render/light_tracer.h"
#include "render/scatter.h"

namespace fsdiff {

namespace {

// Connects a light ray's vertices to the camera and deposits them in their
// pixels (not yet divided by the number of rays).
class CameraConnections final : public LightRayObserver, public VertexLighting {
  public:
    CameraConnections(const detail::SceneData& scene, const Camera& camera, int width, int height,
                      LightPaths mode, Rng& rng, RayCounters& counters,
                      std::vector<LightDeposit>& deposits)
        : scene_(scene),
          camera_(camera),
          width_(width),
          height_(height),
          mode_(mode),
          rng_(rng),
          counters_(counters),
          deposits_(deposits) {}

    void segment(const PathState&, float) override {}
    VertexLighting* lighting() override { return this; }

    // A lobe seen directly: the camera's own paths count it (Diffracted).
    void at_lobe_exit(const diffraction::Lobe& lobe, const LobeExit& exit, double scale,
                      const PathState& path) override {
        if (mode_ != LightPaths::All)
            return;
        // A pinhole gets an exit point aimed at it (as a point light does,
        // render/integrator.cpp).
        vec3 x = exit.point.value_or(vec3(0.0f));
        float factor = exit.point ? 1.0f : 0.0f;
        if (const auto eye = camera_.pinhole()) {
            const TargetedExit t = targeted_exit(lobe, exit.attempts, *eye, rng_);
            x = t.point;
            factor = t.factor;
        }
        if (!(factor > 0.0f))
            return;
        CameraConnection c;
        if (!camera_.connect(x, c))
            return;
        const double g = lobe_toward(lobe, glm::dvec3(c.w), scale, false).g;
        if (!(g > 0.0))
            return;
        add(path.beta * static_cast<float>(g * static_cast<double>(factor)), x, c);
    }

    void at_surface(const Interaction& it, const vec3& wo_local, const PathState& path) override {
        if (mode_ == LightPaths::Diffracted && path.diffractions == 0)
            return;  // the camera's own paths count it
        const Bsdf& bsdf = *it.material->bsdf;
        if (bsdf.is_delta())
            return;
        CameraConnection c;
        if (!camera_.connect(it.sp.p, c))
            return;
        const Spectrum f = bsdf.eval(wo_local, it.frame.to_local(c.w));
        add(path.beta * f, offset_ray_origin(it.sp, it.ng, c.w), c);
    }

  private:
    void add(const Spectrum& power_times_f, const vec3& origin, const CameraConnection& c) {
        if (is_black(power_times_f))
            return;
        ++counters_.shadow;
        if (scene_.bvh.occluded(origin, c.target - origin, 1.0f))
            return;
        const Spectrum value = power_times_f * c.importance;
        if (!std::isfinite(value.x + value.y + value.z))
            return;
        const int px = std::min(static_cast<int>(c.raster.x), width_ - 1);
        const int py = std::min(static_cast<int>(c.raster.y), height_ - 1);
        const std::size_t k = 3 * (static_cast<std::size_t>(py) * static_cast<std::size_t>(width_) +
                                   static_cast<std::size_t>(px));
        for (int ch = 0; ch < 3; ++ch)
            deposits_.push_back({k + static_cast<std::size_t>(ch), static_cast<double>(value[ch])});
    }

    const detail::SceneData& scene_;
    const Camera& camera_;
    int width_, height_;
    LightPaths mode_;
    Rng& rng_;
    RayCounters& counters_;
    std::vector<LightDeposit>& deposits_;
};

}  // namespace

std::vector<double> trace_camera_light_paths(const detail::SceneData& scene,
                                             const IntegratorSettings& settings,
                                             const Camera& camera, int width, int height,
                                             std::uint64_t seed, std::uint64_t rays,
                                             RenderProgress& progress) {
    // Directional lights shoot at the geometry: only surfaces and lobes
    // are connected to the camera.
    const LightTracingBounds bounds = scene_light_tracing_bounds(scene);
    const std::size_t size = 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    return reduce_light_rays(
        seed, kLightPathStream, rays, size, progress,
        [&](Rng& rng, WorkCounters& counters, std::vector<LightDeposit>& deposits) {
            CameraConnections connections(scene, camera, width, height, settings.light_paths, rng,
                                          counters.rays, deposits);
            trace_light_ray(scene, settings, bounds, rng, counters.rays, &counters.diffraction,
                            connections);
        });
}

}  // namespace fsdiff
