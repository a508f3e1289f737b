#include "render/integrator.h"

#include <chrono>

#include "core/frame.h"
#include "geometry/ray_offset.h"
#include "render/diffraction_vertex.h"
#include "render/direct_light.h"
#include "render/interaction.h"

namespace fsdiff {

namespace {

// The path's state between vertices.
struct PathState {
    vec3 o, d;            // the next ray
    Spectrum beta{1.0f};  // throughput
    bool specular;        // the ray was chosen by a delta lobe (or is the camera ray)
    float prev_pdf;       // its density per unit solid angle, for MIS at emission it hits
    vec3 prev_p;          // where it was chosen
};

// Scatters the path through the lobe: next-event estimation from the exit
// point, then a lobe sample. Returns false when the path ends here.
// `scale` is 1 / (the probability of having chosen the lobe).
bool scatter_through_lobe(const detail::SceneData& scene, const IntegratorSettings& settings,
                          const diffraction::Lobe& lobe, double scale, PathState& path,
                          Spectrum& radiance, Rng& rng, RayCounters& counters,
                          DiffractionCounters& dc) {
    const auto exit = lobe.sample_exit_point(rng.uniform(), {rng.uniform(), rng.uniform()});
    if (!exit) {
        ++dc.no_exit;
        return false;
    }
    const vec3 x(*exit);
    const glm::dvec3 axis = lobe.aperture().d;
    const auto t0 = std::chrono::steady_clock::now();
    if (settings.strategy != Strategy::BsdfOnly && !scene.light_sampler.empty()) {
        // g per unit solid angle is g_xi cos(theta_o); the lobe's own density
        // per unit solid angle is pdf_xi cos(theta_o) (lobe.h).
        const auto respond = [&](const vec3& wi) {
            const glm::dvec3 w(wi);
            const double cos_o = glm::dot(w, axis);
            if (!(cos_o > 0.0))
                return VertexResponse{};
            const glm::dvec2 xi = lobe.to_xi(w);
            return VertexResponse{Spectrum(static_cast<float>(lobe.eval(xi) * cos_o * scale)),
                                  static_cast<float>(lobe.pdf(xi) * cos_o)};
        };
        radiance += path.beta * sample_direct_light(
                                    scene, settings.strategy, x, [&](const vec3&) { return x; },
                                    respond, rng, counters);
    }
    LobeContinuation next;
    const bool ok = sample_lobe_direction(lobe, scale, rng, next);
    dc.eval_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok)
        return false;
    path.beta *= next.throughput_factor;
    path.specular = false;
    path.prev_pdf = next.pdf;
    path.prev_p = x;
    path.o = x;  // off every surface: outside the projected obstacle (lobe.h)
    path.d = next.d;
    ++dc.diffracted;
    return true;
}

}  // namespace

Spectrum trace_path(const detail::SceneData& scene, const IntegratorSettings& settings, vec3 o,
                    vec3 d, Rng& rng, RayCounters& counters,
                    DiffractionCounters* diffraction_counters, const PathStart& start) {
    Spectrum radiance(0.0f);
    PathState path{o, d, Spectrum(1.0f), start.specular, start.pdf, o};
    const DiffractionConfig* diffraction = scene.footprint ? settings.diffraction : nullptr;
    int diffractions = 0;
    ++counters.camera;
    for (int depth = 0;; ++depth) {
        const RayHit hit = scene.bvh.intersect(path.o, path.d);
        if (!hit.valid()) {
            radiance += path.beta * scene.background;
            break;
        }
        const Interaction it = make_interaction(scene, hit);

        if (it.area_light >= 0) {
            const auto& light = static_cast<const AreaLight&>(*scene.lights[it.area_light]);
            const Spectrum le = light.emitted(-path.d);
            if (!is_black(le)) {
                if (path.specular || settings.strategy == Strategy::BsdfOnly) {
                    radiance += path.beta * le;
                } else if (settings.strategy == Strategy::Mis) {
                    const float light_pdf =
                        scene.light_sampler.pmf(static_cast<std::size_t>(it.area_light)) *
                        light.pdf(path.prev_p, it.sp.p, path.d);
                    radiance += path.beta * le * power_heuristic(path.prev_pdf, light_pdf);
                }
            }
        }
        if (depth >= settings.max_depth)
            break;

        bool diffracted = false;
        if (diffraction) {
            diffraction::Lobe lobe;
            const double p_lobe =
                choose_lobe(*scene.footprint, *diffraction, *it.material, it.sp.p, it.ng, path.o,
                            path.d, diffractions, lobe, path.beta, rng, *diffraction_counters);
            if (p_lobe > 0.0) {
                if (!scatter_through_lobe(scene, settings, lobe, 1.0 / p_lobe, path, radiance, rng,
                                          counters, *diffraction_counters))
                    break;
                ++diffractions;
                diffracted = true;
            }
        }

        if (!diffracted) {
            const Bsdf& bsdf = *it.material->bsdf;
            const vec3 wo_local = it.frame.to_local(-path.d);
            if (!bsdf.is_delta() && settings.strategy != Strategy::BsdfOnly &&
                !scene.light_sampler.empty()) {
                const auto origin = [&](const vec3& wi) {
                    return offset_ray_origin(it.sp, it.ng, wi);
                };
                const auto respond = [&](const vec3& wi) {
                    const vec3 wi_local = it.frame.to_local(wi);
                    return VertexResponse{bsdf.eval(wo_local, wi_local),
                                          bsdf.pdf(wo_local, wi_local)};
                };
                radiance += path.beta * sample_direct_light(scene, settings.strategy, it.sp.p,
                                                            origin, respond, rng, counters);
            }

            const vec2 u(rng.uniform(), rng.uniform());
            const auto bs = bsdf.sample(wo_local, u, rng.uniform());
            if (!bs || is_black(bs->weight))
                break;
            path.beta *= bs->weight;
            path.specular = bs->delta;
            path.prev_pdf = bs->pdf;
            path.prev_p = it.sp.p;
            path.d = glm::normalize(it.frame.to_world(bs->wi));
            path.o = offset_ray_origin(it.sp, it.ng, path.d);
        }
        ++counters.bounce;

        if (depth + 1 >= settings.russian_roulette_depth) {
            const float q = std::min(0.95f, max_component(path.beta));
            if (!(rng.uniform() < q))
                break;
            path.beta /= q;
        }
    }
    return radiance;
}

}  // namespace fsdiff
