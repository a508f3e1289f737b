#include "render/integrator.h"

#include <algorithm>
#include <vector>

#include "core/frame.h"
#include "geometry/ray_offset.h"
#include "render/diffraction_vertex.h"
#include "render/direct_light.h"
#include "render/edge_connection.h"
#include "render/interaction.h"
#include "render/pixel_connections.h"
#include "render/scatter.h"

namespace fsdiff {

namespace {

// How many light samples a lobe's next-event estimation takes: one per
// `per` edge pieces. A light at a point is reached from an exit point aimed
// at it, on one piece: where the lobe is the thin-screen projection of a
// whole block (tens of pieces) only a few pieces' exit points see the
// light (beneath a floating block, over its far edge), and one sample
// finds them rarely, with a large weight. Both the lobe's construction and
// its evaluation cost about in proportion to its pieces, so this keeps the
// samples' share of the cost. Measured (docs/DIFFRACTION.md, "Light samples
// at a lobe"): on radio_building at 32 paths, shadow cells over the
// brightest lit cell in 3 of 24 renders with one sample, none with this.
int lobe_light_samples(const diffraction::Lobe& lobe, int per) {
    if (per <= 0)
        return 1;
    const auto pieces = static_cast<int>(lobe.aperture().edges.size());
    return std::clamp((pieces + per - 1) / per, 1, kMaxLobeLightSamples);
}

// The two densities per unit area at a surface point y (normal ng; world,
// m) of the paths a lobe's lit points share with its continuations, without
// the choice of the light (both choose it as light sampling does): the lit
// point's, a ray of `light` meeting y; the continuation's, drawn from the
// lobe's exit point e with density lobe_pdf per unit solid angle there. A
// light not at a point shoots no such ray (0).
struct LitPointDensities {
    double light_ray = 0, lobe = 0;
};
LitPointDensities lit_point_densities(const Light& light, const vec3& y, const vec3& ng,
                                      const vec3& e, double lobe_pdf) {
    LitPointDensities p;
    const glm::dvec3 n(ng), to_e(e - y);
    const double d = glm::length(to_e);
    if (d > 0.0)
        p.lobe = lobe_pdf * std::abs(glm::dot(n, to_e)) / (d * d * d);
    const LightAnchor anchor = light.anchor();
    if (!light.is_delta() || anchor.at_infinity)
        return p;
    const glm::dvec3 from_light(y - anchor.position);
    const double r = glm::length(from_light);
    if (!(r > 0.0))
        return p;
    const glm::dvec3 w = from_light / r;
    p.light_ray = static_cast<double>(light.emission_direction_pdf(vec3(w))) *
                  std::abs(glm::dot(n, w)) / (r * r);
    return p;
}

// The power heuristic's weight of `count` draws of density `pdf` against
// `other_count` of `other_pdf` (one measure), in double: the densities per
// unit area span many decades, and the two sides' weights must sum to 1.
double lit_point_weight(int count, double pdf, int other_count, double other_pdf) {
    const double mine = count * pdf;
    if (!(mine > 0.0))
        return 0.0;
    const double t = other_count * other_pdf / mine;
    return 1.0 / (1.0 + t * t);
}

// Next-event estimation of a camera or sensor path at each vertex type.
class PathLighting final : public VertexLighting {
  public:
    PathLighting(const detail::SceneData& scene, const IntegratorSettings& settings, Rng& rng,
                 RayCounters& counters, Spectrum& radiance, int lit_points,
                 const PixelSample* numbers)
        : scene_(scene),
          settings_(settings),
          rng_(rng),
          counters_(counters),
          radiance_(radiance),
          lit_points_(numbers ? lit_points : 0),
          numbers_(numbers) {}

    // g per unit solid angle is g_xi cos(theta_o); the lobe's own density
    // per unit solid angle is pdf_xi cos(theta_o) (lobe.h).
    void at_lobe_exit(const diffraction::Lobe& lobe, const LobeExit& exit, double scale,
                      const PathState& path) override {
        if (!enabled())
            return;
        // A light at a point gets an exit point aimed at it (the lobe's
        // pattern along an edge is narrower than the spread of its exit
        // points: docs/ALGORITHM.md section 5); the others the path's own.
        // A delta light's sample takes no MIS weight: the lobe's density
        // (the costly part of the response) is then not asked for.
        bool delta = false;
        const auto place = [&](const Light& light) {
            const LightAnchor anchor = light.anchor();
            delta = light.is_delta();
            if (!delta || anchor.at_infinity)
                return exit.point ? LightingPoint{*exit.point, 1.0f}
                                  : LightingPoint{vec3(0.0f), 0.0f};
            const TargetedExit t = targeted_exit(lobe, exit.attempts, anchor.position, rng_);
            return LightingPoint{t.point, t.factor};
        };
        const auto respond = [&](const vec3&, const vec3& wi) {
            const LobeValue v = lobe_toward(lobe, glm::dvec3(wi), scale, !delta);
            return VertexResponse{Spectrum(static_cast<float>(v.g)), static_cast<float>(v.pdf)};
        };
        // n light samples, each with 1/n of the weight: with the lobe's
        // continuation, whose power-heuristic weight sums to 1 with one
        // light sample's at every direction, the mean is unchanged.
        const int samples = lobe_light_samples(lobe, settings_.lobe_pieces_per_light_sample);
        Spectrum sum(0.0f);
        for (int i = 0; i < samples; ++i)
            sum += sample_direct_light_placed(
                scene_, settings_.strategy, place,
                [&](const vec3& ref, const vec3&) { return ref; }, respond, rng_, counters_);
        radiance_ += path.beta * sum / static_cast<float>(samples);
    }

    void at_surface(const Interaction& it, const vec3& wo_local, const PathState& path) override {
        const Bsdf& bsdf = *it.material->bsdf;
        if (bsdf.is_delta() || !enabled())
            return;
        // After a lobe that also connected to lit points, a light at a point
        // seen from a surface those connections reach is shared with them.
        const bool shared = path.lit_point_directions > 0 && !it.material->diffraction;
        const auto place = [&](const Light& light) {
            if (!shared)
                return LightingPoint{it.sp.p, 1.0f};
            const LitPointDensities p = lit_point_densities(light, it.sp.p, it.ng, path.prev_p,
                                                            static_cast<double>(path.prev_pdf));
            return LightingPoint{
                it.sp.p, static_cast<float>(lit_point_weight(path.lit_point_directions, p.lobe,
                                                             lit_points_, p.light_ray))};
        };
        const auto origin = [&](const vec3&, const vec3& wi) {
            return offset_ray_origin(it.sp, it.ng, wi);
        };
        const auto respond = [&](const vec3&, const vec3& wi) {
            const vec3 wi_local = it.frame.to_local(wi);
            return VertexResponse{bsdf.eval(wo_local, wi_local), bsdf.pdf(wo_local, wi_local)};
        };
        radiance_ += path.beta * sample_direct_light_placed(scene_, settings_.strategy, place,
                                                            origin, respond, rng_, counters_);
    }

    // Lit points (docs/ALGORITHM.md section 6, "Lit surfaces through an edge
    // the camera sees"): `lit_points_` times, a light at a point, a ray from
    // it to the surface point y it meets (a non-diffracting, non-delta
    // surface: that ray's density for y is then known), the lobe evaluated
    // towards y from an exit point aimed at it, and the shadow ray between
    // them. Each is combined by the power heuristic (per unit area at y)
    // with the `directions` continuations, which reach y and take a light
    // sample there (at_surface above).
    bool at_lobe_lit_points(const diffraction::Lobe& lobe, int exit_attempts, double scale,
                            int directions, const PathState& path) override {
        if (!lit_points_here_ || lit_points_ <= 0 || !enabled() ||
            settings_.strategy != Strategy::Mis || settings_.max_depth < 2)
            return false;
        Spectrum sum(0.0f);
        for (int k = 0; k < lit_points_; ++k) {
            // (Stratified over the pixel.)
            const vec3 u(lit_point_numbers(*numbers_, k, lit_points_));
            sum += lit_point(lobe, exit_attempts, scale, directions,
                             glm::min(u, vec3(0x1.fffffep-1f)));
        }
        radiance_ += path.beta * sum / static_cast<float>(lit_points_);
        return true;
    }

    bool active() const override { return enabled(); }

    /// Off at a vertex whose light paths are another strategy's.
    void set_enabled(bool on) { on_ = on; }
    /// Whether a lobe at the coming vertex takes the path's lit points.
    void set_lit_points_here(bool on) { lit_points_here_ = on; }

  private:
    bool enabled() const {
        return on_ && settings_.strategy != Strategy::BsdfOnly && !scene_.light_sampler.empty();
    }

    // One lit point's contribution without the path's throughput; `u` draws
    // the light (x) and the ray's direction (y, z).
    Spectrum lit_point(const diffraction::Lobe& lobe, int exit_attempts, double scale,
                       int directions, const vec3& u) {
        const std::size_t index = scene_.light_sampler.sample(u.x);
        const float pmf = scene_.light_sampler.pmf(index);
        const Light& light = *scene_.lights[index];
        if (!light.is_delta() || light.anchor().at_infinity)
            return Spectrum(0.0f);
        const EmissionSample ray =
            light.sample_emission(vec2(0.0f), vec2(u.y, u.z), vec3(0.0f), 0.0f);
        if (is_black(ray.power))
            return Spectrum(0.0f);
        ++counters_.bounce;
        const RayHit hit = scene_.bvh.intersect(ray.o, ray.d);
        if (!hit.valid())
            return Spectrum(0.0f);
        const Interaction y = make_interaction(scene_, hit);
        const Bsdf& bsdf = *y.material->bsdf;
        if (y.material->diffraction || bsdf.is_delta())
            return Spectrum(0.0f);
        const TargetedExit exit = targeted_exit(lobe, exit_attempts, y.sp.p, rng_);
        if (!(exit.factor > 0.0f))
            return Spectrum(0.0f);
        const glm::dvec3 to_y(y.sp.p - exit.point);
        const double d = glm::length(to_y);
        if (!(d > 0.0))
            return Spectrum(0.0f);
        const vec3 w(to_y / d);
        const LobeValue v = lobe_toward(lobe, glm::dvec3(w), scale);
        if (!(v.g > 0.0))
            return Spectrum(0.0f);
        const Spectrum f = bsdf.eval(y.frame.to_local(-w), y.frame.to_local(-ray.d));
        if (is_black(f))
            return Spectrum(0.0f);
        // The light's ray met y first; the exit point's segment to it remains.
        const vec3 target = offset_ray_origin(y.sp, y.ng, -w);
        ++counters_.shadow;
        if (scene_.bvh.occluded(exit.point, target - exit.point, 1.0f))
            return Spectrum(0.0f);
        const LitPointDensities p = lit_point_densities(light, y.sp.p, y.ng, exit.point, v.pdf);
        if (!(p.light_ray > 0.0))
            return Spectrum(0.0f);
        // The light's intensity towards y (its power per ray times the
        // direction's density) over r^2; the lobe's value per unit area at
        // y; y's density per unit area, pmf p.light_ray.
        const double r = static_cast<double>(hit.t);
        const Spectrum li =
            ray.power *
            static_cast<float>(static_cast<double>(light.emission_direction_pdf(ray.d)) / (r * r));
        const double g_area = v.g * std::abs(glm::dot(glm::dvec3(y.ng), glm::dvec3(w))) / (d * d);
        const double weight = lit_point_weight(lit_points_, p.light_ray, directions, p.lobe);
        return f * li *
               static_cast<float>(static_cast<double>(exit.factor) * g_area * weight /
                                  (static_cast<double>(pmf) * p.light_ray));
    }

    bool on_ = true;

    const detail::SceneData& scene_;
    const IntegratorSettings& settings_;
    Rng& rng_;
    RayCounters& counters_;
    Spectrum& radiance_;
    int lit_points_;              // per lobe that takes them (PathStart::first_lobe_lit_points)
    const PixelSample* numbers_;  // their numbers' source (none without it)
    bool lit_points_here_ = false;
};

// Emission of the area light the path hit, MIS-weighted against the
// light sampling that could have found it from the previous vertex.
Spectrum emission_seen(const detail::SceneData& scene, const IntegratorSettings& settings,
                       const Interaction& it, const PathState& path) {
    const auto& light = static_cast<const AreaLight&>(*scene.lights[it.area_light]);
    const Spectrum le = light.emitted(-path.d);
    if (is_black(le))
        return le;
    if (path.specular || settings.strategy == Strategy::BsdfOnly)
        return path.beta * le;
    if (settings.strategy != Strategy::Mis)
        return Spectrum(0.0f);
    const float light_pdf = scene.light_sampler.pmf(static_cast<std::size_t>(it.area_light)) *
                            light.pdf(path.prev_p, it.sp.p, path.d);
    return path.beta * le * power_heuristic(path.prev_pdf, light_pdf);
}

// The first vertex's connection direction (PathStart::first_vertex): a
// direction drawn from the connections at the hit `it` that the path
// arrived at along d_in and left through its shader with throughput
// path.vertex_beta, traced as a path of its own whose paths of two or more
// segments share the power heuristic with the BSDF's (one-segment paths,
// emission it meets, are the BSDF's and the light sampling's). Its three
// numbers, and its relays' at its first lobe, are the pixel sample's
// `numbers` (stratified over the pixel).
Spectrum first_vertex_connection(const detail::SceneData& scene, const IntegratorSettings& settings,
                                 const Interaction& it, const vec3& d_in, const PathState& path,
                                 EdgeConnection& connection, const PixelSample& numbers, Rng& rng,
                                 RayCounters& counters, DiffractionCounters* dc) {
    const glm::dvec3& choice = numbers.choice;
    vec3 w;
    float pdf = 0.0f;
    if (!connection.sample(choice.x, {choice.y, choice.z}, w, pdf))
        return Spectrum(0.0f);
    const Bsdf& bsdf = *it.material->bsdf;
    const vec3 wo_local = it.frame.to_local(-d_in), wi_local = it.frame.to_local(w);
    const Spectrum f = bsdf.eval(wo_local, wi_local);
    if (is_black(f))
        return Spectrum(0.0f);
    PathStart start;
    start.specular = false;
    start.pdf = pdf;
    start.first_emission = false;
    start.continuation_weight = power_heuristic(pdf, bsdf.pdf(wo_local, wi_local));
    start.relays = connection.has_pairs() ? &connection : nullptr;
    start.relay_choice = start.relays ? &numbers.relay : nullptr;
    // Its first hit is the camera path's second vertex: one scattering
    // event fewer (else its longest paths would be counted by it alone).
    IntegratorSettings rest = settings;
    rest.max_depth = settings.max_depth - 1;
    rest.russian_roulette_depth = std::max(0, settings.russian_roulette_depth - 1);
    const vec3 o = offset_ray_origin(it.sp, it.ng, w);
    return path.vertex_beta * f * (1.0f / pdf) *
           trace_path(scene, rest, o, w, rng, counters, dc, start);
}

}  // namespace

Spectrum trace_path(const detail::SceneData& scene, const IntegratorSettings& settings, vec3 o,
                    vec3 d, Rng& rng, RayCounters& counters,
                    DiffractionCounters* diffraction_counters, const PathStart& start) {
    Spectrum radiance(0.0f);
    PathState first;
    first.o = o;
    first.d = d;
    first.specular = start.specular;
    first.prev_pdf = start.pdf;
    first.prev_p = o;
    first.relays = start.relays;
    first.relay_choice = start.relay_choice;
    PathLighting lighting(scene, settings, rng, counters, radiance, start.first_lobe_lit_points,
                          start.first_vertex_numbers);
    ++counters.camera;
    float bsdf_weight = 1.0f;       // the first vertex's BSDF direction against its connections'
    std::vector<PathState> splits;  // the first lobe's other directions
    const int first_lobe_splits =
        settings.light_paths == LightPaths::Off ? std::max(1, start.first_lobe_splits) : 1;
    // Russian roulette compares a split path with its share (1/n) of the
    // throughput, as a light ray's (light_tracer.cpp).
    const float split_reference = 1.0f / static_cast<float>(first_lobe_splits);
    const auto trace_from = [&](PathState& path, int first_depth, float reference) {
        for (int depth = first_depth;; ++depth) {
            const RayHit hit = scene.bvh.intersect(path.o, path.d);
            const bool counts = depth > 0 || start.first_emission;
            if (!hit.valid()) {
                if (counts)
                    radiance += path.beta * scene.background;
                break;
            }
            const Interaction it = make_interaction(scene, hit);
            if (it.area_light >= 0 && counts)
                radiance += emission_seen(scene, settings, it, path);
            if (depth == 0)
                path.beta *= start.continuation_weight;
            if (depth == 1)
                path.beta *= bsdf_weight;
            if (depth >= settings.max_depth)
                break;
            // Beside a camera's light paths (render/camera_light_paths.h) a
            // non-delta shader choice at the first vertex hands the rest to
            // them: its later lobes (Diffracted) or all of it, its light
            // sampling included (All, where the first vertex takes no lobe
            // either).
            const bool all = settings.light_paths == LightPaths::All;
            const bool first_beside_light_paths =
                depth == 0 && settings.light_paths != LightPaths::Off;
            if (first_beside_light_paths && all) {
                path.surface_only = true;
                lighting.set_enabled(false);
            }
            const vec3 d_in = path.d;
            path.vertex_beta = Spectrum(0.0f);
            lighting.set_lit_points_here(depth == 0);
            const bool scattered =
                scatter(scene, settings, Transport::Radiance, it, path, rng, diffraction_counters,
                        &lighting, depth == 0 && first_lobe_splits > 1 ? &splits : nullptr,
                        first_lobe_splits);
            path.relays = nullptr;
            path.relay_choice = nullptr;
            // At a camera path's first vertex, a non-delta shader choice (whatever
            // its own sample gave) also leaves in a connection direction.
            EdgeConnection* const at_first =
                depth == 0 && start.first_vertex ? start.first_vertex->at(it.sp.p, it.ng) : nullptr;
            if (at_first && !is_black(path.vertex_beta) && !it.material->bsdf->is_delta()) {
                EdgeConnection& c = *at_first;
                c.set_point(scene, it.sp.p);
                // A delta sample (a mixture's mirror part) is no connection's.
                if (scattered && !path.specular)
                    bsdf_weight = power_heuristic(path.prev_pdf, c.pdf(path.d));
                const Spectrum part = first_vertex_connection(scene, settings, it, d_in, path, c,
                                                              *start.first_vertex_numbers, rng,
                                                              counters, diffraction_counters);
                radiance += part;
                if (start.first_vertex_part)
                    *start.first_vertex_part += part;
                // The BSDF's direction is a path from the first vertex too: its
                // first lobe gets the point's relays, as the connection's does.
                if (c.has_pairs())
                    path.relays = &c;
            }
            if (!scattered)
                break;
            if (first_beside_light_paths) {
                lighting.set_enabled(true);
                const bool handed_over = !path.specular && path.diffractions == 0;
                if (handed_over && all)
                    break;
                path.surface_only = handed_over;
            }
            ++counters.bounce;
            if (depth == 0 && path.diffractions > 0)
                reference = split_reference;  // the first lobe was split
            if (!survive_russian_roulette(settings, depth, reference, path, rng))
                break;
        }
    };
    trace_from(first, 0, 1.0f);
    // The first lobe's other directions (PathStart::first_lobe_splits): each
    // the rest of a path from there.
    for (PathState& split : splits) {
        ++counters.bounce;
        split.relays = nullptr;  // (the main path's are cleared after its first hit)
        split.relay_choice = nullptr;
        if (survive_russian_roulette(settings, 0, split_reference, split, rng))
            trace_from(split, 1, split_reference);
    }
    return radiance;
}

}  // namespace fsdiff
