#include "render/scatter.h"

#include <algorithm>

#include "core/phase_clock.h"

#include "render/diffraction_vertex.h"
#include "render/edge_connection.h"

namespace fsdiff {

namespace {

// The lobe's continuation drawn from the mixture (1 - kRelayShare) lobe +
// kRelayShare relays (a relay's direction from `relay_choice` if not
// null), weighted by the mixture's density. Its `pdf` (for
// MIS against light sampling where the ray meets an emitter) is the lobe's
// own, as the lobe's next-event estimation weighs itself with (the two
// weights must sum to 1; the mixture's density is positive wherever the
// lobe's is).
bool sample_lobe_or_relay(const diffraction::Lobe& lobe, double scale, const EdgeConnection& relays,
                          const glm::dvec3* relay_choice, Rng& rng, LobeContinuation& out) {
    const bool from_relay = rng.uniform() < static_cast<float>(kRelayShare);
    double u_select = rng.uniform_double();
    glm::dvec2 u(rng.uniform_double(), rng.uniform_double());
    if (from_relay && relay_choice) {
        u_select = relay_choice->x;
        u = {relay_choice->y, relay_choice->z};
    }
    vec3 d;
    if (from_relay) {
        float pdf = 0.0f;
        if (!relays.sample(u_select, u, d, pdf))
            return false;
    } else {
        const diffraction::LobeSample s = lobe.sample(u_select, u);
        if (!(s.weight > 0.0))
            return false;
        d = glm::normalize(vec3(lobe.to_world(s.xi)));
    }
    const glm::dvec3 w(d);
    const double cos_o = glm::dot(w, lobe.aperture().d);
    if (!(cos_o > 0.0))
        return false;
    const glm::dvec2 xi = lobe.to_xi(w);
    const double pdf = (1.0 - kRelayShare) * lobe.pdf(xi) * cos_o +
                       kRelayShare * static_cast<double>(relays.pdf(d));
    const double g = lobe.eval(xi) * cos_o * scale;
    if (!(pdf > 0.0) || !(g > 0.0))
        return false;
    out.d = d;
    out.throughput_factor = static_cast<float>(g / pdf);
    out.pdf = static_cast<float>(lobe.pdf(xi) * cos_o);
    return true;
}

// The lobe's exit point (three random numbers).
LobeExit draw_exit(const diffraction::Lobe& lobe, Rng& rng) {
    LobeExit out;
    const auto exit =
        lobe.sample_exit_point(rng.uniform(), {rng.uniform(), rng.uniform()}, &out.attempts);
    if (exit)
        out.point = vec3(*exit);
    return out;
}

// Through the lobe taken with probability 1 / scale from its exit point
// `exit`: the vertex's next-event estimation there (unless `lighted`: the
// caller has made it), then `directions` lobe directions (the first into
// `path`, the others appended to `splits`), each with 1 / directions of the
// throughput.
bool scatter_through_lobe(const detail::SceneData& scene, const diffraction::Lobe& lobe,
                          const LobeExit& exit, double scale, int directions, PathState& path,
                          Rng& rng, DiffractionCounters& dc, VertexLighting* lighting, bool lighted,
                          std::vector<PathState>* splits) {
    const double t0 = phase_seconds();
    const int attempts = exit.attempts;
    if (lighting && !lighted)
        lighting->at_lobe_exit(lobe, exit, scale, path);
    // A sensor path's first lobe, unsplit, may draw from its relays (below).
    // Connections to lit surfaces share the continuations' paths only where
    // these are the lobe's own samples (not the relays' mixture).
    const bool may_relay = path.relays && directions == 1;
    const bool lit_points = lighting && !may_relay &&
                            lighting->at_lobe_lit_points(lobe, attempts, scale, directions, path);
    // A sensor path's first lobe near a pair entry's first edge: the
    // continuation's mixture with the relays to the pairs' second edges,
    // from an exit point aimed at the main relay's second edge (the lobe
    // along its edge is narrower than its exit points' spread, as for a
    // light at a point; the aimed exit's weight keeps the model's mean,
    // its lost paths included, so it is drawn even where the lobe's own
    // exit point was not found).
    const EdgeConnection* relays = nullptr;
    thread_local EdgeConnection relay;
    if (may_relay) {
        const diffraction::Aperture& ap = lobe.aperture();
        path.relays->relays(vec3(ap.p), ap.footprint_radius + ap.sigma, vec3(ap.d), relay);
        if (!relay.empty())
            relays = &relay;
    }
    vec3 x = exit.point.value_or(vec3(0.0f));
    if (relays) {
        const TargetedExit aimed = targeted_exit(lobe, attempts, relays->relay_target(), rng);
        if (!(aimed.factor > 0.0f))
            return false;
        x = aimed.point;
        path.beta *= aimed.factor;
        relay.set_point(scene, x);
        // No relay placed there: the lobe's own sampling alone.
        if (relay.placed())
            ++dc.relayed;
        else
            relays = nullptr;
    } else if (!exit.point) {
        ++dc.no_exit;
        return false;
    }
    const PathState arriving = path;
    bool any = false;
    for (int i = 0; i < directions; ++i) {
        LobeContinuation next;
        if (!(relays ? sample_lobe_or_relay(lobe, scale, *relays, path.relay_choice, rng, next)
                     : sample_lobe_direction(lobe, scale / directions, rng, next)))
            continue;
        PathState out = arriving;
        out.beta *= next.throughput_factor;
        out.specular = false;
        out.prev_pdf = next.pdf;
        out.prev_p = x;
        out.o = x;  // off every surface: outside the projected obstacle (lobe.h)
        out.d = next.d;
        out.lit_point_directions = lit_points ? directions : 0;
        ++out.diffractions;
        ++dc.diffracted;
        if (!any)
            path = out;
        else
            splits->push_back(out);
        any = true;
    }
    dc.eval_seconds += phase_seconds() - t0;
    return any;
}

bool scatter_at_surface(const Interaction& it, Transport mode, PathState& path, Rng& rng,
                        VertexLighting* lighting) {
    const Bsdf& bsdf = *it.material->bsdf;
    const vec3 wo_local = it.frame.to_local(-path.d);
    if (lighting)
        lighting->at_surface(it, wo_local, path);
    path.lit_point_directions = 0;
    path.vertex_beta = path.beta;
    const vec2 u(rng.uniform(), rng.uniform());
    const auto bs = bsdf.sample(wo_local, u, rng.uniform());
    if (!bs || is_black(bs->weight))
        return false;
    path.beta *= mode == Transport::Importance ? bs->weight * sqr(bs->eta) : bs->weight;
    path.specular = bs->delta;
    path.prev_pdf = bs->pdf;
    path.prev_p = it.sp.p;
    path.d = glm::normalize(it.frame.to_world(bs->wi));
    path.o = offset_ray_origin(it.sp, it.ng, path.d);
    return true;
}

}  // namespace

bool scatter(const detail::SceneData& scene, const IntegratorSettings& settings, Transport mode,
             const Interaction& it, PathState& path, Rng& rng, DiffractionCounters* dc,
             VertexLighting* lighting, std::vector<PathState>* splits, int split_directions) {
    if (!scene.footprint || !settings.diffraction)
        return scatter_at_surface(it, mode, path, rng, lighting);
    diffraction::Lobe lobe;
    const LobeChoice c =
        choose_lobe(*scene.footprint, *settings.diffraction, *it.material, it.sp.p, it.ng, path.o,
                    path.d, path.diffractions, path.surface_only, lobe, rng, *dc);
    const int directions = splits ? std::max(1, split_directions) : 1;
    const auto timed_exit = [&] {
        const double t0 = phase_seconds();
        const LobeExit exit = draw_exit(lobe, rng);
        dc->eval_seconds += phase_seconds() - t0;
        return exit;
    };
    // Both parts' light (a path from a sensor, not beside a camera's light
    // paths, which count some of the lobe's paths; a vertex where the shader
    // may continue): the lobe's next-event estimation with all of the
    // vertex's throughput and the shader's with 1 - D of it, whichever
    // continues the path; only the continuation is chosen (docs/ALGORITHM.md
    // section 6, "Both parts' light").
    if (c.exists && c.probability > 0.0 && c.probability < 1.0 && c.diffracted_ratio < 1.0 &&
        lighting && lighting->active() && mode == Transport::Radiance &&
        settings.light_paths == LightPaths::Off) {
        const LobeExit exit = timed_exit();
        const double t0 = phase_seconds();
        lighting->at_lobe_exit(lobe, exit, 1.0, path);
        dc->eval_seconds += phase_seconds() - t0;
        PathState surface = path;
        surface.beta *= static_cast<float>(1.0 - c.diffracted_ratio);
        lighting->at_surface(it, it.frame.to_local(-path.d), surface);
        if (c.taken)
            return scatter_through_lobe(scene, lobe, exit, 1.0 / c.probability, directions, path,
                                        rng, *dc, lighting, true, splits);
        path.beta *= c.surface_factor();
        return scatter_at_surface(it, mode, path, rng, nullptr);
    }
    if (c.taken)
        return scatter_through_lobe(scene, lobe, timed_exit(), 1.0 / c.probability, directions,
                                    path, rng, *dc, lighting, false, splits);
    if (c.exists)
        path.beta *= c.surface_factor();
    return scatter_at_surface(it, mode, path, rng, lighting);
}

bool survive_russian_roulette(const IntegratorSettings& settings, int depth, float reference,
                              PathState& path, Rng& rng) {
    if (depth + 1 < settings.russian_roulette_depth)
        return true;
    const float q = std::min(0.95f, max_component(path.beta) / reference);
    if (!(rng.uniform() < q))
        return false;
    path.beta /= q;
    return true;
}

}  // namespace fsdiff
