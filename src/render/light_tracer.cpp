#include "render/light_tracer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/diffraction_vertex.h"
#include "render/interaction.h"

namespace fsdiff {

namespace {

// The sphere around the box [lo, hi] (at least 1 mm).
LightTracingBounds sphere_around(const vec3& lo, const vec3& hi) {
    return {0.5f * (lo + hi), std::max(0.5f * glm::length(hi - lo), 1e-3f)};
}

// The scene and the plane (a plane outside the geometry is still lit
// directly).
LightTracingBounds bounds_of(const detail::SceneData& scene, const IrradiancePlane& plane) {
    vec3 lo = scene.bounds_min, hi = scene.bounds_max;
    const auto w = static_cast<float>(plane.columns()), h = static_cast<float>(plane.rows());
    for (const vec2 r : {vec2(0.0f), vec2(w, 0.0f), vec2(0.0f, h), vec2(w, h)}) {
        lo = glm::min(lo, plane.point(r));
        hi = glm::max(hi, plane.point(r));
    }
    return sphere_around(lo, hi);
}

// Deposits each crossing of the plane in its cell (not yet divided by the
// number of rays).
class PlaneCrossings final : public LightRayObserver {
  public:
    PlaneCrossings(const IrradiancePlane& plane, std::vector<LightDeposit>& deposits)
        : plane_(plane), deposits_(deposits) {}
    void segment(const PathState& ray, float t_hit) override {
        std::size_t cell = 0;
        double factor = 0;
        if (!plane_.crossing(ray.o, ray.d, t_hit, cell, factor))
            return;
        const double value = factor * channel_mean(ray.beta);
        if (std::isfinite(value))
            deposits_.push_back({cell, value});
    }
    VertexLighting* lighting() override { return nullptr; }

  private:
    const IrradiancePlane& plane_;
    std::vector<LightDeposit>& deposits_;
};

}  // namespace

LightTracingBounds scene_light_tracing_bounds(const detail::SceneData& scene) {
    return sphere_around(scene.bounds_min, scene.bounds_max);
}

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
    ++counters.camera;
    // Russian roulette compares a ray's power with its power at the light,
    // divided by the splits it came through (a split ray is one of n).
    struct Pending {
        PathState ray;
        int depth;
        float reference;
    };
    // Per thread, reused: no allocation per ray.
    thread_local std::vector<Pending> pending;
    thread_local std::vector<PathState> splits;
    pending.assign(1, {ray, 0, max_component(ray.beta)});
    while (!pending.empty()) {
        Pending p = pending.back();
        pending.pop_back();
        for (int depth = p.depth;; ++depth) {
            const RayHit hit = scene.bvh.intersect(p.ray.o, p.ray.d);
            observer.segment(p.ray, hit.valid() ? hit.t : std::numeric_limits<float>::infinity());
            if (!hit.valid() || depth >= settings.max_depth)
                break;
            const Interaction it = make_interaction(scene, hit);
            splits.clear();
            const int diffractions = p.ray.diffractions;
            if (!scatter(scene, settings, Transport::Importance, it, p.ray, rng,
                         diffraction_counters, observer.lighting(), &splits,
                         settings.light_lobe_splits))
                break;
            ++counters.bounce;
            if (p.ray.diffractions > diffractions && settings.light_lobe_splits > 1)
                p.reference /= static_cast<float>(settings.light_lobe_splits);
            for (PathState& s : splits)
                if (survive_russian_roulette(settings, depth, p.reference, s, rng))
                    pending.push_back({s, depth + 1, p.reference});
            if (!survive_russian_roulette(settings, depth, p.reference, p.ray, rng))
                break;
        }
    }
}

std::vector<double> reduce_light_rays(std::uint64_t seed, std::uint64_t stream, std::uint64_t rays,
                                      std::size_t size, RenderProgress& progress,
                                      const LightRayTrace& trace) {
    // Small enough that a stop is seen within ~1 s at ~1 ms per lobe; a
    // batch holds a few deposits per ray: a few MB.
    constexpr std::uint64_t kChunk = 1024, kBatch = 64;
    const std::uint64_t chunks = (rays + kChunk - 1) / kChunk;
    std::vector<double> sums(size, 0.0);
    std::vector<std::vector<LightDeposit>> batch(kBatch);
    const auto trace_chunk = [&](std::uint64_t chunk, std::vector<LightDeposit>& deposits) {
        deposits.clear();
        if (progress.stop_requested())
            return;
        WorkCounters counters;
        const std::uint64_t begin = chunk * kChunk, end = std::min(rays, begin + kChunk);
        for (std::uint64_t i = begin; i < end; ++i) {
            Rng rng = Rng::for_sample(seed, i, stream);
            trace(rng, counters, deposits);
        }
        counters.samples = end - begin;
        progress.finished(counters);
    };
    for (std::uint64_t first = 0; first < chunks && !progress.stop_requested(); first += kBatch) {
        const std::uint64_t count = std::min(kBatch, chunks - first);
        tbb::parallel_for(std::uint64_t{0}, count,
                          [&](std::uint64_t c) { trace_chunk(first + c, batch[c]); });
        for (std::uint64_t c = 0; c < count; ++c)
            for (const LightDeposit& d : batch[c])
                sums[d.index] += d.value;
    }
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
    return reduce_light_rays(
        seed, 0, rays, cell_count, progress,
        [&](Rng& rng, WorkCounters& counters, std::vector<LightDeposit>& deposits) {
            PlaneCrossings crossings(plane, deposits);
            trace_light_ray(scene, settings, bounds, rng, counters.rays, &counters.diffraction,
                            crossings);
        });
}

}  // namespace fsdiff
