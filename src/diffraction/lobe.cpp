#include "diffraction/lobe.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/discrete_cdf.h"
#include "core/rng.h"
#include "core/truncated_cauchy.h"
#include "diffraction/canonical_distribution.h"
#include "diffraction/lobe_tables.h"

namespace fsdiff::diffraction {

namespace {

// The length whose canonical pattern the proposal uses for a piece: that of
// the geometric edge it was cut from (the pieces of one edge add up
// coherently to that edge's pattern, n times narrower than a piece's own),
// but at most 4 sigma. The beam weights an edge by exp(-s^2 / (4 sigma^2))
// along it, so however long the edge, its pattern along the edge is a
// Gaussian of standard deviation 1 / (2 k sigma) in xi. A segment of length
// L has sin^2(k L xi / 2) zeros at xi = 2 pi m / (k L), and every parallel
// piece shares them; with L the edge's whole chord through the footprint
// (up to 2 R_f = 8 sigma on the slit of docs/DIFFRACTION.md) the first
// zero falls where the Gaussian is still 0.29 of its peak, and weights
// eval / pdf there reached 4000 times their mean. At L = 4 sigma the
// first zero is at xi = pi / (2 k sigma), where the Gaussian is down to
// exp(-pi^2 / 2) ~ 7e-3, and at half power the proposal is 1.2 times wider
// than the Gaussian. Shorter caps widen it further and cost variance where
// the peak matters (3x the standard error at 2 sigma behind a long wall,
// diffraction_render_test).
constexpr double kCoherentLengthSigmas = 4.0;

double proposal_length(const EdgePiece& e, double sigma) {
    return std::min(std::max(e.mask_length, glm::length(e.e)), kCoherentLengthSigmas * sigma);
}

bool inside_triangle(const ProjectedTriangle& t, glm::dvec2 q) {
    double sign = 0.0;
    for (int i = 0; i < 3; ++i) {
        const glm::dvec2 a = t.u[i], b = t.u[(i + 1) % 3];
        const double side = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
        if (side == 0.0)
            continue;
        if (sign == 0.0)
            sign = side;
        else if ((side > 0.0) != (sign > 0.0))
            return false;
    }
    return true;
}

}  // namespace

double lobe_constant(int term, double mask_scale) {
    const double* values = tables::kPlaneIntegralByScale[term == 1 ? 0 : 1];
    if (!(mask_scale > 1.0))
        return values[0];
    const double x = std::min(8.0 * std::log2(mask_scale), double(tables::kScaleSteps));
    const int i = std::min(static_cast<int>(x), tables::kScaleSteps - 1);
    const double f = x - i;
    return (1.0 - f) * values[i] + f * values[i + 1];
}

namespace {

// The specular component of a piece whose face has depth gradient g
// (lobe.h): none for |g| <= 1 (no direction but xi = 0 has xi' = 0), nor
// near |g| = 1, where xi_s reaches the unit circle and grad c diverges.
template <typename Specular>
Specular specular_proposal(glm::dvec2 g) {
    Specular out;
    const double gl = glm::length(g);
    if (!(gl > 1.05) || !std::isfinite(gl))
        return out;
    const double r = 2.0 * gl / (1.0 + gl * gl);  // sin 2a
    const double root = std::sqrt(std::max(0.0, 1.0 - r * r));
    out.center = (r / gl) * g;
    const glm::dvec2 grad_c = out.center / root;  // grad c(xi) = xi / sqrt(1 - |xi|^2)
    const double a = 1.0 - g.x * grad_c.x, b = -g.x * grad_c.y;
    const double c = -g.y * grad_c.x, d = 1.0 - g.y * grad_c.y;
    // |det J| = (|g|^2 + 1) / (|g|^2 - 1) >= 1: the guard is for rounding.
    const double det = a * d - b * c;
    if (!(std::abs(det) > 1e-9) || !std::isfinite(det))
        return out;
    out.j[0] = a;
    out.j[1] = b;
    out.j[2] = c;
    out.j[3] = d;
    out.inverse[0] = d / det;
    out.inverse[1] = -b / det;
    out.inverse[2] = -c / det;
    out.inverse[3] = a / det;
    out.det = std::abs(det);
    return out;
}

glm::dvec2 apply(const double (&m)[4], glm::dvec2 v) {
    return {m[0] * v.x + m[1] * v.y, m[2] * v.x + m[3] * v.y};
}

}  // namespace

Lobe::Lobe(Aperture aperture, const LobeSettings& settings)
    : aperture_(std::move(aperture)), settings_(settings) {
    const std::vector<EdgePiece>& edges = aperture_.edges;
    if (edges.empty() || !(aperture_.power > 0.0))
        return;
    // Per-edge powers P_j (S2.33; S12 = 0 for this mask, lobe_constants.cpp).
    edge_power_.resize(edges.size());
    proposal_scale_.resize(edges.size());
    alpha1_odds_.resize(edges.size());
    specular_.resize(edges.size());
    double sum = 0.0, length_weighted = 0.0;
    for (std::size_t j = 0; j < edges.size(); ++j) {
        const EdgePiece& e = edges[j];
        const double len = glm::length(e.e);
        const double s = e.mask_length > len ? e.mask_length / len : 1.0;
        const double d2 = std::norm(e.a - e.b), m2 = std::norm(0.5 * (e.a + e.b));
        edge_power_[j] = len * len * (d2 * lobe_constant(1, s) + m2 * lobe_constant(2, s));
        proposal_scale_[j] = aperture_.k * proposal_length(e, aperture_.sigma);
        const double t1 = d2 * tables::kSquareIntegral[0], t2 = m2 * tables::kSquareIntegral[1];
        alpha1_odds_[j] = t1 + t2 > 0.0 ? t1 / (t1 + t2) : 0.5;
        specular_[j] = specular_proposal<SpecularProposal>(e.g);
        sum += edge_power_[j];
        length_weighted += edge_power_[j] * std::max(e.mask_length, len);
    }
    if (!(sum > 0.0) || !std::isfinite(sum))
        return;  // no edge carries power: empty
    edge_cdf_.assign(edges.size() + 1, 0.0);
    for (std::size_t j = 0; j < edges.size(); ++j)
        edge_cdf_[j + 1] = edge_cdf_[j] + edge_power_[j] / sum;
    edge_cdf_.back() = 1.0;
    // Exit points come from outline pieces only, chosen with the same
    // powers: creases lie inside the projected obstacle, and a piece wholly
    // outside the footprint disc has no part to start from.
    std::vector<double> exit_power(edges.size(), 0.0);
    double outline = 0.0;
    for (std::size_t j = 0; j < edges.size(); ++j) {
        const EdgePiece& e = edges[j];
        double s0 = 0, s1 = 0;
        if (!e.crease && clip_segment_to_disk(e.v - 0.5 * e.e, e.v + 0.5 * e.e,
                                              aperture_.footprint_radius, s0, s1))
            exit_power[j] = edge_power_[j];
        outline += exit_power[j];
    }
    if (outline > 0.0) {
        exit_cdf_.assign(edges.size() + 1, 0.0);
        for (std::size_t j = 0; j < edges.size(); ++j)
            exit_cdf_[j + 1] = exit_cdf_[j] + exit_power[j] / outline;
        exit_cdf_.back() = 1.0;
    }
    field_ = LobeSimd(edges, aperture_.k);

    // P0_hat (B.14-B.16): a Gaussian of covariance (Sigma0^-1 + sigma_xi^-2 I)^-1
    // around xi = 0 with peak |psi(0)|^2; sigma_xi = sqrt(3) / (k e_avg) with
    // e_avg the power-weighted length of the geometric edges (the mask's scale).
    // Sigma0^-1 is symmetrised and its negative eigenvalues (an aperture whose
    // |psi|^2 is not peaked at 0) are clamped to 0.
    const double e_avg = length_weighted / sum;
    const double inv_var = std::pow(aperture_.k * e_avg, 2) / 3.0;  // sigma_xi^-2
    const auto& c = aperture_.inverse_peak_covariance;
    const double a = c[0], bb = 0.5 * (c[1] + c[2]), d = c[3];
    const double mean = 0.5 * (a + d), dev = std::hypot(0.5 * (a - d), bb);
    const double l1 = std::max(0.0, mean + dev), l2 = std::max(0.0, mean - dev);
    const double det = (l1 + inv_var) * (l2 + inv_var);
    p0_hat_ = det > 0.0 ? 2.0 * kPiD * std::norm(aperture_.psi0) / std::sqrt(det) : 0.0;
    p0_hat_ = std::clamp(p0_hat_, 0.0, aperture_.power);
    d_ = (aperture_.power - p0_hat_) / aperture_.power;
    q_ = (aperture_.power - p0_hat_) / sum;
}

double Lobe::eval(glm::dvec2 xi) const {
    if (empty() || !(glm::dot(xi, xi) < 1.0))
        return 0.0;  // evanescent beyond |xi| = 1
    return std::norm(field_.field(xi)) / aperture_.power;
}

double Lobe::piece_pdf(std::size_t j, glm::dvec2 xi_shifted) const {
    const CanonicalDistribution& one = CanonicalDistribution::get(1);
    const CanonicalDistribution& two = CanonicalDistribution::get(2);
    const glm::dvec2 e = aperture_.edges[j].e;
    const double scale = proposal_scale_[j];  // k L, rad
    const glm::dvec2 zeta =
        (scale / glm::length(e)) *
        glm::dvec2(glm::dot(e, xi_shifted), e.y * xi_shifted.x - e.x * xi_shifted.y);
    const double q = alpha1_odds_[j];
    return scale * scale * (q * one.pdf(zeta) + (1.0 - q) * two.pdf(zeta));
}

double Lobe::mixture_pdf(glm::dvec2 xi) const {
    double p = 0.0;
    for (std::size_t j = 0; j < aperture_.edges.size(); ++j) {
        const double w = edge_cdf_[j + 1] - edge_cdf_[j];
        if (!(w > 0.0))
            continue;
        const SpecularProposal& sp = specular_[j];
        if (sp.det > 0.0)
            p += w * ((1.0 - kSpecularShare) * piece_pdf(j, xi) +
                      kSpecularShare * sp.det * piece_pdf(j, apply(sp.j, xi - sp.center)));
        else
            p += w * piece_pdf(j, xi);
    }
    return p;
}

double Lobe::pdf(glm::dvec2 xi) const {
    if (empty())
        return 0.0;
    const double defensive = settings_.defensive_fraction;
    const double uniform = glm::dot(xi, xi) < 1.0 ? 1.0 / kPiD : 0.0;
    return defensive * uniform + (1.0 - defensive) * mixture_pdf(xi);
}

LobeSample Lobe::sample(double u_select, glm::dvec2 u) const {
    LobeSample out;
    if (empty())
        return out;
    const double defensive = settings_.defensive_fraction;
    if (u_select < defensive) {
        const double r = std::sqrt(u.x), phi = 2.0 * kPiD * u.y;
        out.xi = {r * std::cos(phi), r * std::sin(phi)};
    } else {
        const double v = std::min((u_select - defensive) / (1.0 - defensive), 1.0);
        const std::size_t j = find_cdf_bin(edge_cdf_.data(), edge_cdf_.size() - 1, v);
        double within = (v - edge_cdf_[j]) / (edge_cdf_[j + 1] - edge_cdf_[j]);
        const SpecularProposal& sp = specular_[j];
        bool specular = false;
        if (sp.det > 0.0) {
            specular = within < kSpecularShare;
            within = specular ? within / kSpecularShare
                              : (within - kSpecularShare) / (1.0 - kSpecularShare);
        }
        const int term = within < alpha1_odds_[j] ? 1 : 2;
        const glm::dvec2 zeta = CanonicalDistribution::get(term).sample(u);
        const glm::dvec2 e = aperture_.edges[j].e;
        const glm::dvec2 e_hat = e / glm::length(e), m_hat(e_hat.y, -e_hat.x);
        const glm::dvec2 drawn = (zeta.x * e_hat + zeta.y * m_hat) / proposal_scale_[j];
        out.xi = specular ? sp.center + apply(sp.inverse, drawn) : drawn;
    }
    out.pdf = pdf(out.xi);
    if (glm::dot(out.xi, out.xi) < 1.0 && out.pdf > 0.0)
        out.weight = eval(out.xi) / out.pdf;
    return out;
}

// Edges of one object can lie behind another's projection (a tower
// beside a building): such draws are redrawn, and a lobe whose power sits
// mostly on hidden edges needs more attempts than a lone solid.
constexpr int kExitAttempts = 64;

std::optional<glm::dvec3> Lobe::exit_point_on(const EdgePiece& e, double along,
                                              double u_push) const {
    const double len = glm::length(e.e);
    const glm::dvec2 m_hat(e.e.y / len, -e.e.x / len);
    // The renderer rounds the point to float: the push must also
    // exceed that rounding (16 float ulps of the largest coordinate), or
    // a point just outside the outline could land back on the obstacle.
    const glm::dvec2 on_edge = e.v + (along - 0.5) * e.e;
    // The depth of the edge at that point (linear along it, slope g on its face).
    const double z = e.z + (along - 0.5) * glm::dot(e.g, e.e);
    const glm::dvec3 world =
        glm::abs(aperture_.p + on_edge.x * aperture_.t + on_edge.y * aperture_.b + z * aperture_.d);
    const double min_push = 16.0 * 0x1p-23 * (std::max({world.x, world.y, world.z}) + len);
    const double push = std::max((0.01 + 0.24 * u_push) * len, min_push);
    const glm::dvec2 q = on_edge + push * m_hat;
    for (const ProjectedTriangle& t : aperture_.triangles)
        if (inside_triangle(t, q))
            return std::nullopt;
    return aperture_.p + q.x * aperture_.t + q.y * aperture_.b + z * aperture_.d;
}

std::optional<glm::dvec3> Lobe::sample_exit_point(double u_select, glm::dvec2 u,
                                                  int* attempts) const {
    if (exit_cdf_.empty())
        return std::nullopt;

    // Redraws take fresh numbers from a stream seeded by u (deterministic),
    // independent of the first: the accepted point then has the first
    // attempt's density restricted to the uncovered points, and the mean
    // of `attempts` is 1 / P(a first attempt is uncovered), which
    // sample_exit_point_toward's users rely on.
    const auto bits = [](double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, sizeof b);
        return b;
    };
    Rng redraw(mix64(bits(u_select)) ^ bits(u.x), bits(u.y));
    double us = u_select;
    glm::dvec2 uu = u;
    for (int attempt = 0; attempt < kExitAttempts; ++attempt) {
        if (attempt > 0) {
            us = redraw.uniform_double();
            uu = {redraw.uniform_double(), redraw.uniform_double()};
        }
        const EdgePiece& e =
            aperture_.edges[find_cdf_bin(exit_cdf_.data(), exit_cdf_.size() - 1, us)];
        double s0 = 0, s1 = 0;
        if (!clip_segment_to_disk(e.v - 0.5 * e.e, e.v + 0.5 * e.e, aperture_.footprint_radius, s0,
                                  s1))
            continue;
        if (const auto point = exit_point_on(e, s0 + (s1 - s0) * uu.x, uu.y)) {
            if (attempts)
                *attempts = attempt + 1;
            return point;
        }
    }
    if (attempts)
        *attempts = kExitAttempts;
    return std::nullopt;
}

namespace {

// Where along a piece (`along`: 0 at v - e/2, 1 at v + e/2) the direction
// to `target` lies on the beam's cone: a Cauchy on the piece's part
// [s0, s1] inside the footprint (`aimed` false: no such point to aim at,
// the uniform part only).
struct PieceTarget {
    double s0 = 0, s1 = 0;
    bool in_footprint = false, aimed = false;
    TruncatedCauchy along;
    /// The share of the untruncated Cauchy on [s0, s1].
    double mass() const { return aimed ? along.mass * kInvPiD : 0.0; }
    double uniform_share() const { return aimed ? kTargetedExitUniformShare : 1.0; }
    double density(double x) const {  // per unit of along
        return uniform_share() / (s1 - s0) + (aimed ? (1.0 - uniform_share()) * along.pdf(x) : 0.0);
    }
};

// False when the piece has no part in the footprint.
bool target_piece(const Aperture& ap, const EdgePiece& e, const glm::dvec3& target,
                  PieceTarget& pt) {
    pt.aimed = false;
    pt.in_footprint =
        clip_segment_to_disk(e.v - 0.5 * e.e, e.v + 0.5 * e.e, ap.footprint_radius, pt.s0, pt.s1) &&
        pt.s1 > pt.s0;
    if (!pt.in_footprint)
        return false;
    // The piece in world: from w0 (along = 0) by `edge` per unit of along.
    const glm::dvec2 a = e.v - 0.5 * e.e;
    const glm::dvec3 w0 = ap.p + a.x * ap.t + a.y * ap.b + (e.z - 0.5 * glm::dot(e.g, e.e)) * ap.d;
    const glm::dvec3 edge = e.e.x * ap.t + e.e.y * ap.b + glm::dot(e.g, e.e) * ap.d;
    const double edge_len = glm::length(edge);
    const glm::dvec3 unit = edge / edge_len;
    // The point of the line at distance z along it from w0 whose direction
    // to the target makes the beam's angle with it, cos(beta) = d . u:
    // (z_y - z) / rho_y = cot(beta) (z_y, rho_y: the target's coordinates).
    const glm::dvec3 r = target - w0;
    const double z_y = glm::dot(r, unit);
    const double rho_y = glm::length(r - z_y * unit);
    const double c = glm::dot(ap.d, unit);
    const double sin2 = 1.0 - c * c;
    if (rho_y > 0.0 && sin2 > 1e-12) {
        const double center = (z_y - c * rho_y / std::sqrt(sin2)) / edge_len;
        const double r_y = rho_y / std::sqrt(sin2);  // from the cone's point to the target
        // The pattern's 1 / (2 k sigma) in omega . u, x 1.2 (a Gaussian's
        // half width at half maximum), in along.
        const double gamma = 0.6 * r_y / (ap.k * ap.sigma * sin2) / edge_len;
        pt.aimed = gamma > 0.0 && std::isfinite(center) && std::isfinite(gamma) &&
                   pt.along.init(center, gamma, pt.s0, pt.s1);
    }
    return true;
}

}  // namespace

std::optional<Lobe::TargetedExit> Lobe::sample_exit_point_toward(const glm::dvec3& target,
                                                                 double u_select,
                                                                 glm::dvec3 u) const {
    if (exit_cdf_.empty())
        return std::nullopt;
    // Pieces: a share kTargetedExitUniformShare as the model's (P_j), the
    // rest in proportion to P_j times the share of their Cauchy on them, so
    // that a piece whose part in the footprint holds no point on its cone
    // is seldom chosen, and no piece's weight exceeds 1 / that share (the
    // lobe towards a direction is the sum of every piece's pattern: an exit
    // on one piece can see the target on another's cone). One pass over the
    // pieces; per thread, reused: no allocation per connection.
    const std::size_t n = aperture_.edges.size();
    thread_local std::vector<PieceTarget> targets;
    thread_local std::vector<double> cdf;
    targets.resize(n);
    cdf.assign(n + 1, 0.0);
    double aimed_total = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const double model = exit_cdf_[j + 1] - exit_cdf_[j];
        targets[j].in_footprint = false;
        const bool inside =
            model > 0.0 && target_piece(aperture_, aperture_.edges[j], target, targets[j]);
        cdf[j + 1] = inside ? model * targets[j].mass() : 0.0;  // the aimed weight, for now
        aimed_total += cdf[j + 1];
    }
    const double share = aimed_total > 0.0 ? kTargetedExitUniformShare : 1.0;
    for (std::size_t j = 0; j < n; ++j) {
        const double model = exit_cdf_[j + 1] - exit_cdf_[j];
        const double aimed_j = aimed_total > 0.0 ? cdf[j + 1] / aimed_total : 0.0;
        cdf[j + 1] = cdf[j] + share * model + (1.0 - share) * aimed_j;
    }
    cdf[n] = 1.0;
    const std::size_t chosen = find_cdf_bin(cdf.data(), n, u_select);
    const double p_chosen = cdf[chosen + 1] - cdf[chosen];
    const double model = exit_cdf_[chosen + 1] - exit_cdf_[chosen];
    const PieceTarget& pt = targets[chosen];
    // A piece with no part in the footprint: the model's attempt fails too.
    if (!pt.in_footprint)
        return std::nullopt;
    const double along =
        u.z < pt.uniform_share() ? pt.s0 + (pt.s1 - pt.s0) * u.x : pt.along.sample(u.x);
    const auto point = exit_point_on(aperture_.edges[chosen], along, u.y);
    if (!point)
        return std::nullopt;
    const double ratio_piece = model / p_chosen;
    const double ratio_along = 1.0 / ((pt.s1 - pt.s0) * pt.density(along));
    return TargetedExit{*point, ratio_piece * ratio_along};
}

glm::dvec3 Lobe::to_world(glm::dvec2 xi) const {
    const double z = std::sqrt(std::max(0.0, 1.0 - glm::dot(xi, xi)));
    return xi.x * aperture_.t + xi.y * aperture_.b + z * aperture_.d;
}

glm::dvec2 Lobe::to_xi(const glm::dvec3& omega) const {
    return {glm::dot(omega, aperture_.t), glm::dot(omega, aperture_.b)};
}

}  // namespace fsdiff::diffraction
