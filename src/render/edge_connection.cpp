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

bool place(const DiffractingEdge& edge, int face, const Light& source, const dvec3& x,
           const ConnectionBeam& beam, Placement& p) {
    const LightAnchor light = source.anchor();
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
    if (light.at_infinity) {
        const dvec3 l(light.direction);
        const double c = glm::dot(l, p.u);
        const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
        if (!(s > 1e-6))
            return false;
        p.t_star = z_x - rho_x * c / s;
    } else {
        const dvec3 ry = dvec3(light.position) - p.a;
        const double z_y = glm::dot(ry, p.u);
        const double rho_y = glm::length(ry - z_y * p.u);
        p.t_star = (rho_x * z_y + rho_y * z_x) / (rho_x + rho_y);
    }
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
    const double exit_spread = source.is_delta() && !light.at_infinity
                                   ? 2.0 * beam.sigma * p.r_xe / (p.sin_beta * (p.r_xe + p.r_ey))
                                   : 0.0;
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

// Density per unit area of the face's plane at (t, h).
double area_density(const Placement& p, double t, double h) {
    if (!(t >= 0.0 && t <= p.length && h >= 0.0 && h <= p.h_max))
        return 0.0;
    const double pdf_t = 0.5 * (p.along[0].pdf(t) + p.along[1].pdf(t));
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

// A point just off the edge at its stationary point, outside the solid.
vec3 off_edge(const DiffractingEdge& edge, const Placement& p, const ConnectionBeam& beam) {
    dvec3 out = -edge.face[0].m;
    if (edge.faces == 2) {
        out = -(edge.face[0].m + edge.face[1].m);
        const double len = glm::length(out);
        out = len > 1e-6 ? out / len : edge.face[0].n;
    }
    const double scale = std::max({std::abs(p.e.x), std::abs(p.e.y), std::abs(p.e.z), 1.0});
    return vec3(p.e + std::max(0.02 * beam.sigma, 1e-5 * scale) * out);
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
    return {kTwoPiD / c.wavelength_m, c.sigma_m, c.footprint_radius()};
}

void EdgeConnection::prepare(const detail::SceneData& scene, const ConnectionBeam& beam,
                             const vec3& x0, RayCounters& counters, bool skip_seen_lights) {
    entries_.clear();
    cdf_.clear();
    beam_ = beam;
    sees_a_light_ = false;
    inside_ = false;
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
            if (face < 0 || !place(edge, face, light, x, beam, p) || p.along[0].mass < 0.05 * kPiD)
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
        for (std::size_t i = first; i < entries_.size(); ++i)
            entries_[i].probability *= static_cast<double>(pmf) / sum;
    }
    double total = 0;
    for (const Entry& e : entries_)
        total += e.probability;
    cdf_.reserve(entries_.size() + 1);
    cdf_.push_back(0.0);
    for (Entry& e : entries_) {
        e.probability /= total;
        cdf_.push_back(cdf_.back() + e.probability);
    }
    if (!entries_.empty())
        cdf_.back() = 1.0;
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
        placed_[i].valid = place(scene.diffracting_edges[e.edge], e.face, *scene.lights[e.light],
                                 point_, beam_, placed_[i].p);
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
    const int c = u.x < 0.5 ? 0 : 1;  // the narrow or the wide Cauchy, 1/2 each
    const double uc = c == 0 ? 2.0 * u.x : 2.0 * u.x - 1.0;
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

float EdgeConnection::pdf(const vec3& w) const {
    const dvec3 wd = glm::normalize(dvec3(w));
    double sum = 0;
    for (std::size_t i = 0; i < entries_.size(); ++i)
        if (placed_[i].valid)
            sum += entries_[i].probability * direction_density(placed_[i].p, point_, wd);
    return static_cast<float>(sum);
}

}  // namespace fsdiff
