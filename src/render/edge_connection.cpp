#include "render/edge_connection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/discrete_cdf.h"
#include "core/truncated_cauchy.h"
#include "render/diffraction_vertex.h"
#include "render/light.h"

namespace fsdiff {

namespace {

using glm::dvec3;

// One entry's proposal at a point x: the face's frame, the truncated
// Cauchy along the edge and the truncated exponential into the face; and
// the forward component, directions around `forward`.
struct Placement {
    dvec3 a, u, n, m, e;  // e: the stationary point
    double length = 0;
    double t_star = 0;
    TruncatedCauchy along[2];   // t: narrow, wide
    double foreshortening = 1;  // h_perp / h
    double h_scale = 0, h_mass = 0, h_max = 0;
    double r_xe = 0, r_ey = 0, sin_beta = 0, deflection = 0;
    bool at_infinity = false;
    // The forward component (share forward_share of the entry's draws): a
    // direction forward + xi_par f_par + xi_perp f_perp, normalised.
    double forward_share = 0;
    dvec3 forward{0.0}, f_par{0.0}, f_perp{0.0};
    TruncatedCauchy xi_par, xi_perp;
};

// The forward component. A beam from x travelling nearly as the light does
// past the edge (along forward = the direction from e to the light) hits
// the face about b* = r_xe sin(deflection) from the edge, and the lobe there
// sends its near-forward part, ~ 1 / xi^2 outside the 0th-order mask,
// towards the light: where b* is within R_f (cells near the shadow
// boundary) that part is most of the light (beside radio_building's side
// wall the lobe's light towards the transmitter was 370 times larger at
// hits 9.5 m along the wall than at its edge), and the Keller-point draws
// reach it once in thousands (docs/DIFFRACTION.md, "Edge connections"). Across the edge xi_perp is
// a Cauchy of scale 1 / (k sigma) (about the beam's angular width, wider than the mask), truncated
// to |xi_perp| <= 2 R_f / r_xe; along it xi_par one of the cone's width, hypot(1 / (2 k sigma
// sin(beta)), exit_term) (exit_term = sigma / r_ey for a light at a point: its exit points are
// aimed, render/ integrator.cpp).
void place_forward(Placement& p, const ConnectionBeam& beam, const dvec3& forward,
                   double exit_term) {
    p.forward_share = 0.0;
    const double b_star = p.r_xe * std::sin(p.deflection);
    if (!(b_star < beam.footprint_radius))
        return;
    p.forward = forward;
    const dvec3 par = p.u - glm::dot(p.u, forward) * forward;
    const double len = glm::length(par);
    if (!(len > 1e-6))
        return;
    p.f_par = par / len;
    p.f_perp = glm::cross(forward, p.f_par);
    const double kappa = beam.k * beam.sigma;
    const double max_perp = 2.0 * beam.footprint_radius / p.r_xe;
    const double scale_par = std::hypot(0.5 / (kappa * p.sin_beta), exit_term);
    if (p.xi_perp.init(0.0, 1.0 / kappa, -max_perp, max_perp) &&
        p.xi_par.init(0.0, scale_par, -0.5, 0.5))
        p.forward_share = kConnectionForwardShare;
}

// Where an entry's light comes from: a light, or (a pair's first hop) a
// point just off its second edge.
struct Source {
    dvec3 position{0.0};   // world, m (not at infinity)
    dvec3 direction{0.0};  // of travel (at infinity)
    bool at_infinity = false;
    bool point = false;  // at a point, delta: lobe exits are aimed at it
};

Source source_of(const Light& light) {
    const LightAnchor a = light.anchor();
    return {dvec3(a.position), dvec3(a.direction), a.at_infinity,
            light.is_delta() && !a.at_infinity};
}

Source point_source(const dvec3& position) {
    return {position, dvec3(0.0), false, true};
}

// Where along the edge's line (t from edge.a) the path from x to the
// source through it is stationary (the closed form of place()).
double stationary_along(const DiffractingEdge& edge, const dvec3& x, const Source& source) {
    const dvec3 rel = x - edge.a;
    const double z_x = glm::dot(rel, edge.u);
    const double rho_x = glm::length(rel - z_x * edge.u);
    if (source.at_infinity) {
        const double c = glm::dot(source.direction, edge.u);
        const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
        return s > 1e-6 ? z_x - rho_x * c / s : z_x;
    }
    const dvec3 ry = source.position - edge.a;
    const double z_y = glm::dot(ry, edge.u);
    const double rho_y = glm::length(ry - z_y * edge.u);
    return rho_x + rho_y > 0.0 ? (rho_x * z_y + rho_y * z_x) / (rho_x + rho_y) : z_x;
}

bool place(const DiffractingEdge& edge, int face, const Source& light, const dvec3& x,
           const ConnectionBeam& beam, Placement& p) {
    p.a = edge.a;
    p.u = edge.u;
    p.n = edge.face[face].n;
    p.m = edge.face[face].m;
    p.length = edge.length;
    const dvec3 rel = x - p.a;
    const double z_x = glm::dot(rel, p.u);
    const double rho_x = glm::length(rel - z_x * p.u);
    if (!(rho_x > 1e-9))
        return false;
    p.at_infinity = light.at_infinity;
    // A light travelling along the edge has no stationary point on it.
    if (light.at_infinity && !(std::abs(glm::dot(light.direction, p.u)) < std::sqrt(1.0 - 1e-12)))
        return false;
    p.t_star = stationary_along(edge, x, light);
    p.e = p.a + p.t_star * p.u;
    p.r_xe = glm::length(x - p.e);
    p.sin_beta = rho_x / p.r_xe;
    const dvec3 to_x = (x - p.e) / p.r_xe;
    dvec3 from_light;
    double along;  // dt sin^2(beta) k sigma
    if (light.at_infinity) {
        from_light = dvec3(light.direction);
        along = p.r_xe;
    } else {
        p.r_ey = glm::length(p.e - dvec3(light.position));
        if (!(p.r_ey > 1e-9))
            return false;
        from_light = (p.e - dvec3(light.position)) / p.r_ey;
        along = p.r_xe * p.r_ey / (p.r_xe + p.r_ey);
    }
    p.deflection = std::acos(std::clamp(glm::dot(from_light, to_x), -1.0, 1.0));
    const double dt = along / (beam.k * beam.sigma * p.sin_beta * p.sin_beta);
    // A light at a point gets lobe exit points aimed at it (render/
    // integrator.cpp), found wherever the beam's footprint on the edge
    // (about sigma / sin(beta) along it) holds a point whose direction to
    // the light lies on the beam's cone: the beams that can reach it are
    // those within sigma r_xe / (sin(beta) (r_xe + r_ey)) of t*.
    const double exit_spread =
        light.point ? 2.0 * beam.sigma * p.r_xe / (p.sin_beta * (p.r_xe + p.r_ey)) : 0.0;
    const double gamma = std::max(0.5 * std::hypot(dt, exit_spread), 1e-9 * (p.length + 1.0));
    if (!p.along[0].init(p.t_star, gamma, 0.0, p.length) ||
        !p.along[1].init(p.t_star, kConnectionWideScale * gamma, 0.0, p.length))
        return false;
    const double md = glm::dot(p.m, -to_x);
    p.foreshortening = std::max(std::sqrt(std::max(0.0, 1.0 - md * md)), 0.05);
    p.h_scale = kConnectionDepthSigmas * beam.sigma / p.foreshortening;
    p.h_max = beam.footprint_radius / p.foreshortening;
    p.h_mass = -std::expm1(-p.h_max / p.h_scale);
    place_forward(p, beam, -from_light, light.at_infinity ? 0.0 : beam.sigma / p.r_ey);
    return true;
}

// A relay's placement (edge_connection.h, second order): along the edge,
// Cauchy densities around the point where the direction from x lies on
// the first lobe's cone (omega . u1 = d . u1; Newton from t*), of scale
// half the cone's half width there, 0.3 / (k sigma |d(omega . u1)/dt|)
// (behind the street canyon's blocks 2.23 dB seed to seed at 64 paths;
// 2.28 at the whole half width, 2.91 at twice it), and
// kConnectionWideScale times that; in depth, no farther from the edge than
// x itself less the far-field distance (the ray from x must meet the face
// between x and the edge, far enough to build a lobe).
// False where the cone meets no point of the edge.
bool aim_at_cone(const DiffractingEdge& edge, const dvec3& u1, const dvec3& d, const dvec3& x,
                 const ConnectionBeam& beam, Placement& p) {
    const double c = glm::dot(d, u1);
    double t = p.t_star, slope = 0, residual = 1.0;
    for (int i = 0; i < 12; ++i) {
        const dvec3 v = edge.a + t * edge.u - x;
        const double r = glm::length(v);
        if (!(r > 0.0))
            return false;
        const dvec3 w = v / r;
        const double f = glm::dot(w, u1) - c;
        slope = (glm::dot(edge.u, u1) - glm::dot(w, u1) * glm::dot(w, edge.u)) / r;
        if (!(std::abs(slope) > 1e-12))
            return false;
        const double step = f / slope;
        t = std::clamp(t - step, -edge.length, 2.0 * edge.length);
        residual = std::abs(f);
        if (std::abs(step) < 1e-9 * (edge.length + 1.0))
            break;
    }
    // Newton stopped away from the cone (it misses the edge's line near
    // the edge): no placement.
    const double half_width = 0.6 / (beam.k * beam.sigma);
    if (!(residual < 4.0 * half_width))
        return false;
    const double gamma = std::max(0.5 * half_width / std::abs(slope), 1e-9 * (edge.length + 1.0));
    if (!p.along[0].init(t, gamma, 0.0, edge.length) ||
        !p.along[1].init(t, kConnectionWideScale * gamma, 0.0, edge.length))
        return false;
    // (Nearer than the far-field distance to x, a hit builds no lobe.)
    const double h_x = glm::dot(x - edge.a, p.m) - beam.far_field;
    if (h_x < p.h_max) {
        if (!(h_x > 0.0))
            return false;
        p.h_max = h_x;
        p.h_mass = -std::expm1(-p.h_max / p.h_scale);
    }
    // The forward component, too, on the cone: the direction nearest the
    // light's (from the stationary point) with omega . u1 = c, spread
    // across the cone by its half width, 0.6 / (k sigma sin(beta1)).
    if (p.forward_share > 0.0) {
        const dvec3 across = p.forward - glm::dot(p.forward, u1) * u1;
        const double len = glm::length(across);
        const double sin1 = std::sqrt(std::max(0.0, 1.0 - c * c));
        p.forward_share = 0.0;
        if (len > 1e-6 && sin1 > 1e-6) {
            p.forward = c * u1 + sin1 * across / len;
            p.f_par = (u1 - c * p.forward) / sin1;
            p.f_perp = glm::cross(p.forward, p.f_par);
            if (p.xi_par.init(0.0, 0.6 / (beam.k * beam.sigma * sin1), -0.5, 0.5))
                p.forward_share = kConnectionForwardShare;
        }
    }
    return true;
}

// Density per unit area of the face's plane at (t, h).
double area_density(const Placement& p, double t, double h) {
    if (!(t >= 0.0 && t <= p.length && h >= 0.0 && h <= p.h_max))
        return 0.0;
    const double pdf_t =
        (1.0 - kConnectionWideShare) * p.along[0].pdf(t) + kConnectionWideShare * p.along[1].pdf(t);
    const double pdf_h = std::exp(-h / p.h_scale) / (p.h_scale * p.h_mass);
    return pdf_t * pdf_h;
}

// Solid-angle density at x of direction w (unit) under the Keller-point
// component of one placement.
double keller_density(const Placement& p, const dvec3& x, const dvec3& w) {
    const double cos_q = glm::dot(p.n, w);
    if (!(std::abs(cos_q) > 1e-12))
        return 0.0;
    const double s = glm::dot(p.n, p.a - x) / cos_q;
    if (!(s > 0.0))
        return 0.0;
    const dvec3 q = x + s * w - p.a;
    const double density = area_density(p, glm::dot(q, p.u), glm::dot(q, p.m));
    return density > 0.0 ? density * s * s / std::abs(cos_q) : 0.0;
}

// Solid-angle density of the forward component: the tangent-plane density
// times |v|^3 (v = w / (w . forward), d omega = d^2 xi / |v|^3).
double forward_density(const Placement& p, const dvec3& w) {
    const double c = glm::dot(w, p.forward);
    if (!(c > 0.0))
        return 0.0;
    const dvec3 v = w / c;
    const double density =
        p.xi_par.pdf(glm::dot(v, p.f_par)) * p.xi_perp.pdf(glm::dot(v, p.f_perp));
    return density > 0.0 ? density / (c * c * c) : 0.0;
}

// Solid-angle density at x of direction w (unit) under one placement.
double direction_density(const Placement& p, const dvec3& x, const dvec3& w) {
    double density = (1.0 - p.forward_share) * keller_density(p, x, w);
    if (p.forward_share > 0.0)
        density += p.forward_share * forward_density(p, w);
    return density;
}

// The face of `edge` that is a silhouette seen from x: the one x is in
// front of, when the other (if any) faces away; -1 if none.
int silhouette_face(const DiffractingEdge& edge, const dvec3& x) {
    const auto fronts = [&](int f) { return glm::dot(edge.face[f].n, x - edge.a) > 0.0; };
    if (edge.faces == 1)
        return fronts(0) ? 0 : -1;
    const bool f0 = fronts(0), f1 = fronts(1);
    if (f0 == f1)
        return -1;
    return f0 ? 0 : 1;
}

// A point just off the edge at its point e, outside the solid.
dvec3 off_edge_at(const DiffractingEdge& edge, const dvec3& e, const ConnectionBeam& beam) {
    dvec3 out = -edge.face[0].m;
    if (edge.faces == 2) {
        out = -(edge.face[0].m + edge.face[1].m);
        const double len = glm::length(out);
        out = len > 1e-6 ? out / len : edge.face[0].n;
    }
    const double scale = std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z), 1.0});
    return e + std::max(0.02 * beam.sigma, 1e-5 * scale) * out;
}

// The same at a placement's stationary point.
vec3 off_edge(const DiffractingEdge& edge, const Placement& p, const ConnectionBeam& beam) {
    return vec3(off_edge_at(edge, p.e, beam));
}

// Sine of the angle between the edge and the unit direction w.
double sin_to_edge(const DiffractingEdge& edge, const dvec3& w) {
    const double c = glm::dot(w, edge.u);
    return std::sqrt(std::max(0.0, 1.0 - c * c));
}

// Distance from p to the edge's segment.
double distance_to_edge(const DiffractingEdge& edge, const dvec3& p) {
    const double t = std::clamp(glm::dot(p - edge.a, edge.u), 0.0, edge.length);
    return glm::length(p - (edge.a + t * edge.u));
}

bool visible(const detail::SceneData& scene, const vec3& from, const vec3& to) {
    return !scene.bvh.occluded(from, to - from, 0.9999f);
}

}  // namespace

bool connections_enabled(const detail::SceneData& scene, const IntegratorSettings& settings) {
    return settings.diffraction && settings.connections != Connections::Off &&
           !scene.diffracting_edges.empty() && !scene.light_sampler.empty();
}

namespace {

// Whether x0 lies inside a closed solid, given the first hit `blocker` of
// its ray towards a light (direction `to`): that ray meets the back of a
// face, and so do at least two of three more (away from the light and
// both ways across it). One ray alone can meet a coincident face first: a
// block's bottom face on a ground at its height may report the ground's
// front face (the street canyon's blocks).
bool inside_solid(const detail::SceneData& scene, const vec3& x0, const vec3& to,
                  const RayHit& blocker, RayCounters& counters) {
    const auto from_behind = [&](const RayHit& hit, const vec3& dir) {
        return hit.valid() &&
               glm::dot(scene.meshes[hit.mesh].area_normal(hit.triangle), dir) > 0.0f;
    };
    if (!from_behind(blocker, to))
        return false;
    const vec3 w = glm::normalize(to);
    const vec3 across = glm::normalize(
        glm::cross(w, std::abs(w.y) < 0.9f ? vec3(0.0f, 1.0f, 0.0f) : vec3(1.0f, 0.0f, 0.0f)));
    int behind = 0;
    for (const vec3& dir : {-w, across, -across}) {
        ++counters.shadow;
        behind += from_behind(scene.bvh.intersect(x0, dir), dir) ? 1 : 0;
    }
    return behind >= 2;
}

}  // namespace

ConnectionBeam connection_beam(const IntegratorSettings& settings) {
    const DiffractionConfig& c = *settings.diffraction;
    return {kTwoPiD / c.wavelength_m, c.sigma_m, c.footprint_radius(), c.far_field_m};
}

void EdgeConnection::prepare(const detail::SceneData& scene, const ConnectionBeam& beam,
                             const vec3& x0, RayCounters& counters, bool skip_seen_lights,
                             bool pairs) {
    entries_.clear();
    cdf_.clear();
    beam_ = beam;
    sees_a_light_ = false;
    inside_ = false;
    pairs_ = 0;
    point_ = dvec3(x0);
    edges_ = &scene.diffracting_edges;
    const dvec3 x(x0);
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const float pmf = scene.light_sampler.pmf(l);
        if (!(pmf > 0.0f))
            continue;
        const Light& light = *scene.lights[l];
        const LightAnchor anchor = light.anchor();
        // A cell that sees the light gets its diffracted light beside the
        // direct light, found well enough by its own directions: no entries
        // (and no cost per sample) for it.
        if (skip_seen_lights) {
            ++counters.shadow;
            const vec3 to = anchor.at_infinity ? -anchor.direction : anchor.position - x0;
            const RayHit blocker = scene.bvh.intersect(
                x0, to, anchor.at_infinity ? std::numeric_limits<float>::infinity() : 0.9999f);
            if (!blocker.valid()) {
                sees_a_light_ = true;
                continue;
            }
            // Inside a closed solid (a cell straddling a wall): its entries
            // would all be blocked; none are listed.
            if (inside_solid(scene, x0, to, blocker, counters)) {
                inside_ = true;
                continue;
            }
        }
        const std::size_t first = entries_.size();
        double sum = 0;
        for (std::size_t j = 0; j < scene.diffracting_edges.size(); ++j) {
            const DiffractingEdge& edge = scene.diffracting_edges[j];
            const int face = silhouette_face(edge, x);
            Placement p;
            if (face < 0 || !place(edge, face, source_of(light), x, beam, p) ||
                p.along[0].mass < 0.05 * kPiD)
                continue;
            const vec3 q = off_edge(edge, p, beam);
            counters.shadow += 2;
            if (!visible(scene, x0, q))
                continue;
            const bool lit = anchor.at_infinity ? !scene.bvh.occluded(q, -anchor.direction)
                                                : visible(scene, q, anchor.position);
            if (!lit)
                continue;
            const double spread = anchor.at_infinity ? p.r_xe : p.r_xe * p.r_ey * (p.r_xe + p.r_ey);
            const double w = 1.0 / (spread * p.sin_beta * p.sin_beta *
                                    (p.deflection * p.deflection +
                                     kConnectionDeflectionFloor * kConnectionDeflectionFloor));
            if (!(w > 0.0) || !std::isfinite(w))
                continue;
            entries_.push_back({static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(l),
                                static_cast<std::uint8_t>(face), w});
            sum += w;
        }
        // Second order only where first order finds no edge (its entries
        // would take draws where first order carries the light, and cost up
        // to three shadow rays per pair of edges).
        if (pairs && entries_.size() == first)
            sum = add_pairs(scene, l, counters);
        for (std::size_t i = first; i < entries_.size(); ++i)
            entries_[i].probability *= static_cast<double>(pmf) / sum;
    }
    normalise();
}

void EdgeConnection::normalise() {
    cdf_.clear();
    if (entries_.empty())
        return;
    double total = 0;
    for (const Entry& e : entries_)
        total += e.probability;
    cdf_.reserve(entries_.size() + 1);
    cdf_.push_back(0.0);
    for (Entry& e : entries_) {
        e.probability /= total;
        cdf_.push_back(cdf_.back() + e.probability);
    }
    cdf_.back() = 1.0;
}

double EdgeConnection::add_pairs(const detail::SceneData& scene, std::size_t l,
                                 RayCounters& counters) {
    const Source y = source_of(*scene.lights[l]);
    const dvec3 x = point_;
    const auto& edges = scene.diffracting_edges;
    // The edges the light can light at all: a silhouette seen from it
    // (once per light, not per pair).
    thread_local std::vector<char> lit_edge;
    lit_edge.resize(edges.size());
    for (std::size_t j = 0; j < edges.size(); ++j) {
        const DiffractingEdge& e = edges[j];
        lit_edge[j] = silhouette_face(e, y.at_infinity ? e.a - 1e6 * y.direction : y.position) >= 0;
    }
    const double floor2 = kConnectionDeflectionFloor * kConnectionDeflectionFloor;
    const std::size_t first = entries_.size();
    double sum = 0;
    for (std::size_t j1 = 0; j1 < edges.size(); ++j1) {
        const DiffractingEdge& e1 = edges[j1];
        const int f1 = silhouette_face(e1, x);
        if (f1 < 0)
            continue;
        for (std::size_t j2 = 0; j2 < edges.size(); ++j2) {
            const DiffractingEdge& e2 = edges[j2];
            if (j2 == j1 || !lit_edge[j2])
                continue;
            // The path x -> q1 -> q2 -> y stationary on both edges: each
            // edge's closed form given the other's point, in turn.
            double t2 =
                std::clamp(stationary_along(e2, e1.a + 0.5 * e1.length * e1.u, y), 0.0, e2.length);
            double t1 = 0, t2_free = t2;
            for (int round = 0; round < 4; ++round) {
                t1 = std::clamp(stationary_along(e1, x, point_source(e2.a + t2 * e2.u)), 0.0,
                                e1.length);
                t2_free = stationary_along(e2, e1.a + t1 * e1.u, y);
                t2 = std::clamp(t2_free, 0.0, e2.length);
            }
            if (std::abs(t2_free - t2) > 0.05 * e2.length)
                continue;  // the second edge's stationary point is off it
            const dvec3 q1 = e1.a + t1 * e1.u, q2 = e2.a + t2 * e2.u;
            const dvec3 q1_off = off_edge_at(e1, q1, beam_), q2_off = off_edge_at(e2, q2, beam_);
            const int f2 = silhouette_face(e2, q1_off);
            Placement p;
            if (f2 < 0 || !place(e1, f1, point_source(q2_off), x, beam_, p) ||
                p.along[0].mass < 0.05 * kPiD)
                continue;
            counters.shadow += 1;
            if (!visible(scene, vec3(x), vec3(q1_off)))
                continue;
            counters.shadow += 1;
            const bool lit = y.at_infinity ? !scene.bvh.occluded(vec3(q2_off), vec3(-y.direction))
                                           : visible(scene, vec3(q2_off), vec3(y.position));
            if (!lit)
                continue;
            counters.shadow += 1;
            if (!visible(scene, vec3(q1_off), vec3(q2_off)))
                continue;
            // Two first-order edges in a row (edge_connection.h).
            const double r1 = glm::length(x - q1), r2 = glm::length(q2 - q1);
            const double r3 = y.at_infinity ? 1.0 : glm::length(y.position - q2);
            if (!(r1 > 0.0 && r2 > 0.0 && r3 > 0.0))
                continue;
            const dvec3 w1 = (x - q1) / r1, w2 = (q1 - q2) / r2;
            const dvec3 w3 = y.at_infinity ? y.direction : (q2 - y.position) / r3;
            const double d1 = std::acos(std::clamp(glm::dot(w2, w1), -1.0, 1.0));
            const double d2 = std::acos(std::clamp(glm::dot(w3, w2), -1.0, 1.0));
            const double s1 = sin_to_edge(e1, w1), s2 = sin_to_edge(e2, w2);
            const double spread =
                y.at_infinity ? r1 * r2 * (r1 + r2) : r1 * r2 * r3 * (r1 + r2 + r3);
            const double w =
                1.0 / (spread * s1 * s1 * s2 * s2 * (d1 * d1 + floor2) * (d2 * d2 + floor2));
            if (!(w > 0.0) || !std::isfinite(w))
                continue;
            Entry entry{static_cast<std::uint32_t>(j1), static_cast<std::uint32_t>(l),
                        static_cast<std::uint8_t>(f1), w};
            entry.via = static_cast<std::uint32_t>(j2);
            entry.via_face = static_cast<std::uint8_t>(f2);
            entry.source = q2_off;
            entries_.push_back(entry);
            sum += w;
        }
    }
    pairs_ += entries_.size() - first;
    return sum;
}

void EdgeConnection::relays(const vec3& p, double reach, const vec3& d, EdgeConnection& out) const {
    out.entries_.clear();
    out.cdf_.clear();
    out.placed_.clear();
    out.beam_ = beam_;
    out.pairs_ = 0;
    out.edges_ = edges_;
    out.beam_dir_ = dvec3(d);
    const dvec3 pd(p);
    double best = 0;
    for (const Entry& e : entries_) {
        if (e.via == kNoEdge || !(distance_to_edge((*edges_)[e.edge], pd) <= reach))
            continue;
        Entry relay{e.via, e.light, e.via_face, e.probability};
        relay.cone_edge = e.edge;
        out.entries_.push_back(relay);
        if (e.probability > best) {
            best = e.probability;
            out.target_ = e.source;
        }
    }
    out.normalise();
}

struct EdgeConnection::Placed {
    bool valid = false;
    Placement p;
};

EdgeConnection::EdgeConnection() = default;
EdgeConnection::~EdgeConnection() = default;

void EdgeConnection::set_point(const detail::SceneData& scene, const vec3& x) {
    point_ = dvec3(x);
    placed_.resize(entries_.size());
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const Entry& e = entries_[i];
        const Source source =
            e.via == kNoEdge ? source_of(*scene.lights[e.light]) : point_source(e.source);
        const DiffractingEdge& edge = scene.diffracting_edges[e.edge];
        Placement& p = placed_[i].p;
        placed_[i].valid = place(edge, e.face, source, point_, beam_, p);
        if (placed_[i].valid && e.cone_edge != kNoEdge)
            placed_[i].valid = aim_at_cone(edge, scene.diffracting_edges[e.cone_edge].u, beam_dir_,
                                           point_, beam_, p);
    }
}

bool EdgeConnection::sample(double u_entry, glm::dvec2 u, vec3& w, float& pdf) const {
    if (entries_.empty())
        return false;
    const std::size_t i = find_cdf_bin(cdf_.data(), entries_.size(), u_entry);
    const Placed& placed = placed_[i];
    // u_entry's place within the entry's bin: the choice of component.
    const double u_component =
        std::clamp((u_entry - cdf_[i]) / std::max(cdf_[i + 1] - cdf_[i], 1e-300), 0.0, 1.0);
    if (!placed.valid)
        return false;
    const Placement& p = placed.p;
    if (p.forward_share > 0.0 && u_component < p.forward_share) {
        const dvec3 v =
            p.forward + p.xi_par.sample(u.x) * p.f_par + p.xi_perp.sample(u.y) * p.f_perp;
        w = vec3(glm::normalize(v));
        pdf = this->pdf(w);
        return pdf > 0.0f;
    }
    // The narrow or the wide Cauchy (share kConnectionWideShare).
    constexpr double narrow = 1.0 - kConnectionWideShare;
    const int c = u.x < narrow ? 0 : 1;
    const double uc = c == 0 ? u.x / narrow : (u.x - narrow) / kConnectionWideShare;
    const double t = p.along[c].sample(uc);
    const double h = -p.h_scale * std::log1p(-u.y * p.h_mass);
    const dvec3 to = p.a + t * p.u + h * p.m - point_;
    const double len = glm::length(to);
    if (!(len > 0.0))
        return false;
    w = vec3(to / len);
    pdf = this->pdf(w);
    return pdf > 0.0f;
}

bool EdgeConnection::placed() const {
    for (const Placed& p : placed_)
        if (p.valid)
            return true;
    return false;
}

float EdgeConnection::pdf(const vec3& w) const {
    const dvec3 wd = glm::normalize(dvec3(w));
    double sum = 0;
    for (std::size_t i = 0; i < entries_.size(); ++i)
        if (placed_[i].valid)
            sum += entries_[i].probability * direction_density(placed_[i].p, point_, wd);
    return static_cast<float>(sum);
}

}  // namespace fsdiff
