#include "render/integrator.h"

#include "core/frame.h"
#include "geometry/ray_offset.h"

namespace fsdiff {

namespace {

struct Interaction {
    SurfacePoint sp;
    vec3 ng;  // unit geometric normal, front side (CCW winding)
    Frame frame;
    const detail::Material* material;
    int area_light;  // index into scene.lights, or -1
};

Interaction make_interaction(const detail::SceneData& scene, const RayHit& hit) {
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

// Next-event estimation: one light chosen by power, one point on it, one
// shadow ray. Returns the MIS-weighted contribution, without the path
// throughput.
Spectrum sample_direct(const detail::SceneData& scene, const IntegratorSettings& settings,
                       const Interaction& it, const Bsdf& bsdf, const vec3& wo_local, Rng& rng,
                       RayCounters& counters) {
    const std::size_t index = scene.light_sampler.sample(rng.uniform());
    const float pmf = scene.light_sampler.pmf(index);
    const vec2 u(rng.uniform(), rng.uniform());
    const LightSample ls = scene.lights[index]->sample(it.sp.p, u);
    if (!(ls.pdf > 0.0f) || is_black(ls.li))
        return Spectrum(0.0f);
    const Spectrum f = bsdf.eval(wo_local, it.frame.to_local(ls.wi));
    if (is_black(f))
        return Spectrum(0.0f);

    const vec3 origin = offset_ray_origin(it.sp, it.ng, ls.wi);
    ++counters.shadow;
    // The target is already offset off the light, so t in [0, 1) of the
    // unnormalised direction covers exactly the open segment.
    const bool blocked = ls.at_infinity ? scene.bvh.occluded(origin, ls.wi)
                                        : scene.bvh.occluded(origin, ls.target - origin, 1.0f);
    if (blocked)
        return Spectrum(0.0f);

    const float light_pdf = pmf * ls.pdf;
    float weight = 1.0f;
    if (!ls.delta && settings.strategy == Strategy::Mis)
        weight = power_heuristic(light_pdf, bsdf.pdf(wo_local, it.frame.to_local(ls.wi)));
    return f * ls.li * (weight / light_pdf);
}

}  // namespace

Spectrum trace_path(const detail::SceneData& scene, const IntegratorSettings& settings, vec3 o,
                    vec3 d, Rng& rng, RayCounters& counters) {
    Spectrum radiance(0.0f), beta(1.0f);
    bool specular = true;  // the camera ray: emission seen directly has weight 1
    float prev_bsdf_pdf = 0.0f;
    vec3 prev_p = o;
    ++counters.camera;
    for (int depth = 0;; ++depth) {
        const RayHit hit = scene.bvh.intersect(o, d);
        if (!hit.valid()) {
            radiance += beta * scene.background;
            break;
        }
        const Interaction it = make_interaction(scene, hit);

        if (it.area_light >= 0) {
            const auto& light = static_cast<const AreaLight&>(*scene.lights[it.area_light]);
            const Spectrum le = light.emitted(-d);
            if (!is_black(le)) {
                if (specular || settings.strategy == Strategy::BsdfOnly) {
                    radiance += beta * le;
                } else if (settings.strategy == Strategy::Mis) {
                    const float light_pdf =
                        scene.light_sampler.pmf(static_cast<std::size_t>(it.area_light)) *
                        light.pdf(prev_p, it.sp.p, d);
                    radiance += beta * le * power_heuristic(prev_bsdf_pdf, light_pdf);
                }
            }
        }
        if (depth >= settings.max_depth)
            break;

        const Bsdf& bsdf = *it.material->bsdf;
        const vec3 wo_local = it.frame.to_local(-d);
        if (!bsdf.is_delta() && settings.strategy != Strategy::BsdfOnly &&
            !scene.light_sampler.empty())
            radiance += beta * sample_direct(scene, settings, it, bsdf, wo_local, rng, counters);

        const vec2 u(rng.uniform(), rng.uniform());
        const auto bs = bsdf.sample(wo_local, u, rng.uniform());
        if (!bs || is_black(bs->weight))
            break;
        beta *= bs->weight;
        specular = bs->delta;
        prev_bsdf_pdf = bs->pdf;
        prev_p = it.sp.p;
        d = glm::normalize(it.frame.to_world(bs->wi));
        o = offset_ray_origin(it.sp, it.ng, d);
        ++counters.bounce;

        if (depth + 1 >= settings.russian_roulette_depth) {
            const float q = std::min(0.95f, max_component(beta));
            if (!(rng.uniform() < q))
                break;
            beta /= q;
        }
    }
    return radiance;
}

}  // namespace fsdiff
