#include "render/light_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/diffraction_vertex.h"
#include "render/interaction.h"

namespace fsdiff {

namespace {

LightTracingBounds bounds_of(const detail::SceneData& scene, const IrradiancePlane& plane) {
    vec3 lo = scene.bounds_min, hi = scene.bounds_max;
    const auto w = static_cast<float>(plane.columns()), h = static_cast<float>(plane.rows());
    for (const vec2 r : {vec2(0.0f), vec2(w, 0.0f), vec2(0.0f, h), vec2(w, h)}) {
        lo = glm::min(lo, plane.point(r));
        hi = glm::max(hi, plane.point(r));
    }
    return {0.5f * (lo + hi), std::max(0.5f * glm::length(hi - lo), 1e-3f)};
}

// Adds each crossing of the plane to its cell (not yet divided by the
// number of rays).
class PlaneCrossings final : public LightRayObserver {
  public:
    PlaneCrossings(const IrradiancePlane& plane, std::vector<double>& cells)
        : plane_(plane), cells_(cells) {}
    void segment(const PathState& ray, float t_hit) override {
        std::size_t cell = 0;
        double factor = 0;
        if (!plane_.crossing(ray.o, ray.d, t_hit, cell, factor))
            return;
        const double value =
            factor * static_cast<double>(ray.beta.x + ray.beta.y + ray.beta.z) / 3.0;
        if (std::isfinite(value))
            cells_[cell] += value;
    }
    VertexLighting* lighting() override { return nullptr; }

  private:
    const IrradiancePlane& plane_;
    std::vector<double>& cells_;
};

}  // namespace

void trace_light_ray(const detail::SceneData& scene, const IntegratorSettings& settings,
                     const LightTracingBounds& bounds, Rng& rng, RayCounters& counters,
                     DiffractionCounters* diffraction_counters, LightRayObserver& observer) {
    if (scene.light_sampler.empty())
        return;
    const std::size_t index = scene.light_sampler.sample(rng.uniform());
    const float pmf = scene.light_sampler.pmf(index);
    const vec2 u_position(rng.uniform(), rng.uniform());
    const vec2 u_direction(rng.uniform(), rng.uniform());
    const EmissionSample e =
        scene.lights[index]->sample_emission(u_position, u_direction, bounds.center, bounds.radius);
    if (is_black(e.power) || !(pmf > 0.0f))
        return;
    PathState ray;
    ray.beta = e.power / pmf;
    ray.o = e.o;
    ray.d = e.d;
    // Russian roulette compares the ray's power with its power at the light.
    const float start_power = max_component(ray.beta);
    ++counters.camera;
    for (int depth = 0;; ++depth) {
        const RayHit hit = scene.bvh.intersect(ray.o, ray.d);
        observer.segment(ray, hit.valid() ? hit.t : std::numeric_limits<float>::infinity());
        if (!hit.valid() || depth >= settings.max_depth)
            break;
        const Interaction it = make_interaction(scene, hit);
        if (!scatter(scene, settings, Transport::Importance, it, ray, rng, diffraction_counters,
                     observer.lighting()))
            break;
        ++counters.bounce;
        if (!survive_russian_roulette(settings, depth, start_power, ray, rng))
            break;
    }
}

std::vector<double> reduce_light_rays(std::uint64_t seed, std::uint64_t stream, std::uint64_t rays,
                                      std::size_t size, RenderProgress& progress,
                                      const LightRayTrace& trace) {
    // Small enough that a stop is seen within ~1 s at ~1 ms per lobe.
    constexpr std::uint64_t kChunk = 1024;
    const std::uint64_t chunks = (rays + kChunk - 1) / kChunk;
    std::vector<double> sums = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::uint64_t>(0, chunks, 1), std::vector<double>(size, 0.0),
        [&](const tbb::blocked_range<std::uint64_t>& range, std::vector<double> acc) {
            for (std::uint64_t chunk = range.begin(); chunk != range.end(); ++chunk) {
                if (progress.stop_requested())
                    return acc;
                WorkCounters counters;
                const std::uint64_t end = std::min(rays, (chunk + 1) * kChunk);
                for (std::uint64_t i = chunk * kChunk; i < end; ++i) {
                    Rng rng = Rng::for_sample(seed, i, stream);
                    trace(rng, counters, acc);
                }
                counters.samples = end - chunk * kChunk;
                progress.finished(counters);
            }
            return acc;
        },
        [](std::vector<double> a, const std::vector<double>& b) {
            for (std::size_t k = 0; k < a.size(); ++k)
                a[k] += b[k];
            return a;
        });
    for (double& v : sums)
        v /= static_cast<double>(rays);
    return sums;
}

std::vector<double> trace_light_rays(const detail::SceneData& scene,
                                     const IntegratorSettings& settings,
                                     const IrradiancePlane& plane, std::uint64_t seed,
                                     std::uint64_t rays, RenderProgress& progress) {
    const std::size_t cell_count =
        static_cast<std::size_t>(plane.columns()) * static_cast<std::size_t>(plane.rows());
    const LightTracingBounds bounds = bounds_of(scene, plane);
    return reduce_light_rays(seed, 0, rays, cell_count, progress,
                             [&](Rng& rng, WorkCounters& counters, std::vector<double>& cells) {
                                 PlaneCrossings crossings(plane, cells);
                                 trace_light_ray(scene, settings, bounds, rng, counters.rays,
                                                 &counters.diffraction, crossings);
                             });
}

}  // namespace fsdiff
