#include "render/light_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "render/diffraction_vertex.h"
#include "render/interaction.h"

namespace fsdiff {

namespace {

// The sphere directional lights shoot at: it must hold the geometry and
// the plane (a plane outside the geometry is still lit directly).
struct LightTracingBounds {
    vec3 center{0.0f};
    float radius = 1.0f;  // m
};

LightTracingBounds bounds_of(const detail::SceneData& scene, const IrradiancePlane& plane) {
    vec3 lo = scene.bounds_min, hi = scene.bounds_max;
    const auto w = static_cast<float>(plane.columns()), h = static_cast<float>(plane.rows());
    for (const vec2 r : {vec2(0.0f), vec2(w, 0.0f), vec2(0.0f, h), vec2(w, h)}) {
        lo = glm::min(lo, plane.point(r));
        hi = glm::max(hi, plane.point(r));
    }
    return {0.5f * (lo + hi), std::max(0.5f * glm::length(hi - lo), 1e-3f)};
}

// Traces one light ray and adds its crossings to `cells` (not yet divided
// by the number of rays).
void trace_light_ray(const detail::SceneData& scene, const IntegratorSettings& settings,
                     const IrradiancePlane& plane, const LightTracingBounds& bounds, Rng& rng,
                     RayCounters& counters, DiffractionCounters* diffraction_counters,
                     std::vector<double>& cells) {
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
    const Spectrum start = e.power / pmf;
    Spectrum beta = start;
    vec3 o = e.o, d = e.d;
    const DiffractionConfig* diffraction = scene.footprint ? settings.diffraction : nullptr;
    int diffractions = 0;
    ++counters.camera;
    for (int depth = 0;; ++depth) {
        const RayHit hit = scene.bvh.intersect(o, d);
        std::size_t cell = 0;
        double factor = 0;
        if (plane.crossing(o, d, hit.t, cell, factor)) {
            const double value = factor * static_cast<double>(beta.x + beta.y + beta.z) / 3.0;
            if (std::isfinite(value))
                cells[cell] += value;
        }
        if (!hit.valid() || depth >= settings.max_depth)
            break;
        const Interaction it = make_interaction(scene, hit);

        bool diffracted = false;
        if (diffraction) {
            diffraction::Lobe lobe;
            const double p_lobe =
                choose_lobe(*scene.footprint, *diffraction, *it.material, it.sp.p, it.ng, o, d,
                            diffractions, lobe, beta, rng, *diffraction_counters);
            if (p_lobe > 0.0) {
                const auto t0 = std::chrono::steady_clock::now();
                const auto exit =
                    lobe.sample_exit_point(rng.uniform(), {rng.uniform(), rng.uniform()});
                LobeContinuation next;
                const bool ok = exit && sample_lobe_direction(lobe, 1.0 / p_lobe, rng, next);
                diffraction_counters->eval_seconds +=
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                if (!exit)
                    ++diffraction_counters->no_exit;
                if (!ok)
                    break;
                beta *= next.throughput_factor;
                o = vec3(*exit);  // off every surface (lobe.h)
                d = next.d;
                ++diffraction_counters->diffracted;
                ++diffractions;
                diffracted = true;
            }
        }
        if (!diffracted) {
            // Shaders are used as if symmetric (light_tracer.h).
            const vec3 wo_local = it.frame.to_local(-d);
            const vec2 u(rng.uniform(), rng.uniform());
            const auto bs = it.material->bsdf->sample(wo_local, u, rng.uniform());
            if (!bs || is_black(bs->weight))
                break;
            beta *= bs->weight;
            d = glm::normalize(it.frame.to_world(bs->wi));
            o = offset_ray_origin(it.sp, it.ng, d);
        }
        ++counters.bounce;

        if (depth + 1 >= settings.russian_roulette_depth) {
            // Relative to the ray's power at the light: the throughput here
            // is in watts, not a dimensionless factor.
            const float q = std::min(0.95f, max_component(beta) / max_component(start));
            if (!(rng.uniform() < q))
                break;
            beta /= q;
        }
    }
}

}  // namespace

std::vector<double> trace_light_rays(
    const detail::SceneData& scene, const IntegratorSettings& settings,
    const IrradiancePlane& plane, std::uint64_t seed, std::uint64_t rays,
    const std::function<bool()>& stop,
    const std::function<void(std::uint64_t, const RayCounters&, const DiffractionCounters&)>&
        chunk_done) {
    // Small enough that a stop is seen within ~1 s at ~1 ms per lobe.
    constexpr std::uint64_t kChunk = 1024;
    const std::uint64_t chunks = (rays + kChunk - 1) / kChunk;
    const std::size_t cell_count =
        static_cast<std::size_t>(plane.columns()) * static_cast<std::size_t>(plane.rows());
    const LightTracingBounds bounds = bounds_of(scene, plane);
    std::vector<double> sums = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::uint64_t>(0, chunks, 1), std::vector<double>(cell_count, 0.0),
        [&](const tbb::blocked_range<std::uint64_t>& range, std::vector<double> acc) {
            for (std::uint64_t chunk = range.begin(); chunk != range.end(); ++chunk) {
                if (stop())
                    return acc;
                RayCounters ray_counters;
                DiffractionCounters diffraction_counters;
                const std::uint64_t end = std::min(rays, (chunk + 1) * kChunk);
                for (std::uint64_t i = chunk * kChunk; i < end; ++i) {
                    Rng rng = Rng::for_sample(seed, i, 0);
                    trace_light_ray(scene, settings, plane, bounds, rng, ray_counters,
                                    &diffraction_counters, acc);
                }
                chunk_done(end - chunk * kChunk, ray_counters, diffraction_counters);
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

}  // namespace fsdiff
