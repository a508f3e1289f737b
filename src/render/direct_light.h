// Next-event estimation shared by every vertex type of the path tracer: a
// surface (BSDF), a diffraction lobe's exit point and an irradiance-plane
// cell. One light chosen by power, one point on it, one shadow ray, and
// the power-heuristic weight against the vertex's own sampling density.
//
// Measures: the light's density and the vertex's density are both per unit
// solid angle at the reference point. Returns radiance-weighted
// contributions without the path throughput.
#pragma once

#include "core/rng.h"
#include "fsdiff/render.h"
#include "render/integrator.h"
#include "render/scene_data.h"

namespace fsdiff {

/// What a vertex does with light arriving from direction wi: its
/// "BSDF times cosine" (any unit the caller's estimator needs) and the
/// density (per unit solid angle) with which it would itself sample wi.
struct VertexResponse {
    Spectrum f{0.0f};
    float pdf = 0.0f;
};

/// Where a vertex's next-event estimation for a chosen light starts (the
/// point lights are sampled from, and the shadow rays') and a factor on
/// its contribution (0: none).
struct LightingPoint {
    vec3 ref{0.0f};
    float factor = 1.0f;
};

/// `place(light)`: the LightingPoint for the chosen light (it may use
/// random numbers: a lobe's exit point aimed at a point light,
/// render/integrator.cpp); `origin(ref, wi)`: the shadow ray's start for
/// direction wi from that point; `respond(ref, wi)`: the vertex's response
/// there. The response is asked before the shadow ray is traced, which is
/// skipped when it is zero. Consumes three random numbers (light, point on
/// it) besides place's.
template <typename Place, typename Origin, typename Respond>
Spectrum sample_direct_light_placed(const detail::SceneData& scene, Strategy strategy,
                                    Place&& place, Origin&& origin, Respond&& respond, Rng& rng,
                                    RayCounters& counters) {
    const std::size_t index = scene.light_sampler.sample(rng.uniform());
    const float pmf = scene.light_sampler.pmf(index);
    const LightingPoint at = place(*scene.lights[index]);
    const vec2 u(rng.uniform(), rng.uniform());
    if (!(at.factor > 0.0f))
        return Spectrum(0.0f);
    const LightSample ls = scene.lights[index]->sample(at.ref, u);
    if (!(ls.pdf > 0.0f) || is_black(ls.li))
        return Spectrum(0.0f);
    const VertexResponse r = respond(at.ref, ls.wi);
    if (is_black(r.f))
        return Spectrum(0.0f);

    const vec3 o = origin(at.ref, ls.wi);
    ++counters.shadow;
    // The target is already offset off the light, so t in [0, 1) of the
    // unnormalised direction covers exactly the open segment.
    const bool blocked =
        ls.at_infinity ? scene.bvh.occluded(o, ls.wi) : scene.bvh.occluded(o, ls.target - o, 1.0f);
    if (blocked)
        return Spectrum(0.0f);

    const float light_pdf = pmf * ls.pdf;
    float weight = 1.0f;
    if (!ls.delta && strategy == Strategy::Mis)
        weight = power_heuristic(light_pdf, r.pdf);
    return r.f * ls.li * (at.factor * weight / light_pdf);
}

/// `ref`: the point lights are sampled from; `origin(wi)`: the shadow ray's
/// start for direction wi; `respond(wi)`: the vertex's response. The
/// response is asked before the shadow ray is traced, which is skipped
/// when it is zero. Consumes three random numbers (light, point on it).
template <typename Origin, typename Respond>
Spectrum sample_direct_light(const detail::SceneData& scene, Strategy strategy, const vec3& ref,
                             Origin&& origin, Respond&& respond, Rng& rng, RayCounters& counters) {
    return sample_direct_light_placed(
        scene, strategy,
        [&](const Light&) {
            return LightingPoint{ref, 1.0f};
        },
        [&](const vec3&, const vec3& wi) { return origin(wi); },
        [&](const vec3&, const vec3& wi) { return respond(wi); }, rng, counters);
}

}  // namespace fsdiff
