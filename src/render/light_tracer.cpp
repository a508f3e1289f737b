#include "render/light_tracer.h"

#include <chrono>
#include <cmath>

#include "render/diffraction_vertex.h"
#include "render/interaction.h"

namespace fsdiff {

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
    Spectrum beta = e.power / pmf;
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
            const float q = std::min(0.95f, max_component(beta) / max_component(e.power / pmf));
            if (!(rng.uniform() < q))
                break;
            beta /= q;
        }
    }
}

}  // namespace fsdiff
