// The free-space diffraction lobe of one interaction (docs/ALGORITHM.md sections
// 3-5): the aperture's edge waves with their powers, the 0th-order estimate,
// and an importance sampler whose pdf is exactly the density it samples.
//
// Measure and units. Directions are xi = (omega.t, omega.b), the direction
// cosines of the outgoing direction omega in the lobe frame (t, b, d) of
// aperture.h; omega.d = cos(theta_o) = sqrt(1 - |xi|^2) > 0, |xi| < 1.
// - eval(xi) = g_xi(xi) = |psi_hat(xi)|^2 / P_A, per unit xi-area, with
//   psi_hat from the single-precision SIMD kernel (lobe_simd.h; within 1e-6
//   of max|psi_hat| of the double reference lobe_field)
//   (dimensionless ratio of powers per unit xi-area): the fraction of the
//   power the obstacle intercepts that is diffracted into d^2xi, the 0th
//   order removed. 0 for |xi| >= 1 (evanescent). Per unit solid angle
//   (dw = d^2xi / cos(theta_o)) it is g_omega = g_xi cos(theta_o).
// - pdf(xi): the density of sample() per unit xi-area, on the whole xi
//   plane (the sampler can return |xi| >= 1; such samples carry weight 0).
//   Per unit solid angle: pdf(xi) cos(theta_o).
// - A sample's weight is eval / pdf at the sampled xi, the same in either
//   measure: E[weight h(xi)] = int g_xi h d^2xi for any h.
// - P_A (the intercepted power, unit-power beam), P0_hat (B.16), D = (P_A -
//   P0_hat) / P_A (S3.1) and Q = (P_A - P0_hat) / sum_j P_j (S3.2) are
//   dimensionless. int g_xi d^2xi is the true diffracted fraction; D is the
//   seed's Gaussian estimate of it.
//
// The sampler (docs/ALGORITHM.md section 5), a mixture whose pdf is evaluated
// exactly, term by term, with the probabilities it actually uses:
// - with probability `defensive_fraction`, xi uniform on the unit disk
//   (pdf 1/pi): keeps the pdf positive wherever the lobe is, including
//   directions beyond the tables' canonical square;
// - otherwise edge j with probability P_j / sum P (P_j of S2.33 with the
//   constants of the piece's mask, lobe_tables.h), then the alpha1 term with
//   probability q_j = |a-b|^2 T1 / (|a-b|^2 T1 + |(a+b)/2|^2 T2) (T the
//   constants of the table's domain) or else the alpha2 term, zeta from that
//   term's table (canonical_distribution.h) and xi = (zeta_x e^ + zeta_y m^) / (k L),
//   so that p_xi = (k L)^2 p_zeta. L is the length of the geometric edge the
//   piece was cut from (mask_length: the pieces of one edge add up
//   coherently to that edge's narrower pattern), capped at 4 sigma: the
//   beam's Gaussian profile along a longer edge limits its pattern's
//   narrowness (lobe.cpp, proposal_length).
// - a piece on a face steeper than 45 degrees to the beam (|g| > 1.05) has a
//   second component: its face's own transform peaks where the shifted
//   direction xi' = xi - c(xi) g (edge_wave.h) vanishes away from 0, at the
//   face's specular direction xi_s = g^ 2|g| / (1 + |g|^2) (|xi_s| = sin 2a,
//   tan a = |g|), where the mask leaves a ring of the lobe that the
//   forward component misses (weights up to 1e4 on a street canyon's
//   walls). With probability kSpecularShare the piece's zeta is drawn
//   as above for xi', and xi = xi_s + J^-1 xi' with J = I - g (grad c)^T at
//   xi_s, the map linearised there: p_xi = |det J| (k L)^2 p_zeta.
// The cross term, the depth phase, the rest of the face slopes and the
// mask of longer edges are left to the weights.
#pragma once

#include <optional>
#include <vector>

#include "diffraction/aperture.h"
#include "diffraction/lobe_simd.h"

namespace fsdiff::diffraction {

/// The share of a steep piece's draws that go to its specular component.
constexpr double kSpecularShare = 0.5;
/// The share of a targeted exit point's draws (sample_exit_point_toward)
/// that choose the piece, and the point along it, as the model does.
constexpr double kTargetedExitUniformShare = 0.25;

struct LobeSettings {
    /// Probability of the uniform-disk component of the sampler.
    double defensive_fraction = 0.01;
};

struct LobeSample {
    glm::dvec2 xi{0.0};  ///< direction cosines in the lobe frame
    double pdf = 0;      ///< density per unit xi-area (pdf(xi))
    double weight = 0;   ///< eval(xi) / pdf(xi); 0 if |xi| >= 1 or the lobe is empty
};

class Lobe {
  public:
    /// The empty lobe: no edges, D = 0, eval = pdf = 0.
    Lobe() = default;
    explicit Lobe(Aperture aperture, const LobeSettings& settings = {});

    bool empty() const { return edge_cdf_.empty(); }
    const Aperture& aperture() const { return aperture_; }

    double eval(glm::dvec2 xi) const;
    double pdf(glm::dvec2 xi) const;
    /// Draws xi from three uniforms in [0, 1): u_select picks the mixture
    /// component, u the point within it.
    LobeSample sample(double u_select, glm::dvec2 u) const;

    /// True when some outline (non-crease) piece carries power, so that
    /// sample_exit_point can succeed.
    bool has_exit() const { return !exit_cdf_.empty(); }
    /// A start point for the diffracted ray, world coordinates (m): a point
    /// on an outline (non-crease) edge piece chosen with probability
    /// P_j / sum P over those pieces, uniform along the part
    /// of the piece inside the footprint, pushed outward along m^ by 1 % to
    /// 25 % of the piece's length (at least 16 float ulps of the point's
    /// coordinates, so that rounding to float keeps it outside), at the depth of the edge there
    /// (not R_f / 2 downstream of p, as the paper's code: a sloped edge can lie farther downstream
    /// than that, and the ray would start behind it). Points whose projection falls on the obstacle
    /// (a concave corner) are redrawn (up to 64 times, with fresh numbers derived from u); empty if
    /// none is found or the lobe is empty. The returned point's projection is
    /// outside every projected triangle of the aperture.
    /// `attempts` (optional) receives the number of points drawn, the last
    /// one returned (all of them, 64, when none was found).
    std::optional<glm::dvec3> sample_exit_point(double u_select, glm::dvec2 u,
                                                int* attempts = nullptr) const;

    /// An exit point for connecting the lobe to the point `target` (world,
    /// m; a point light, a camera): drawn like sample_exit_point's first
    /// attempt (push, coverage), except that a share
    /// 1 - kTargetedExitUniformShare of the piece choices favours the pieces
    /// whose part in the footprint holds the point from which the direction
    /// to `target` lies on the piece's Keller cone (omega . u = d . u, u the
    /// piece's direction in world), and the same share of the points along
    /// the piece is a Cauchy around that point (the lobe's pattern along an
    /// edge is about 1 / (2 k sigma) wide in omega . u, so a uniform point
    /// finds it only one time in k sigma sin^2(beta) L / r or so).
    /// `weight` is the model's density (piece and point along it) over this
    /// one's, at most 16, so that for any f,
    /// E[weight f(point)] = E[f(p) 1(p not covered)] with p the first
    /// attempt of sample_exit_point; empty when the point is covered (a
    /// concave corner) or the piece has no part in the footprint. Times the
    /// attempts that sample_exit_point took for the lobe's own exit point,
    /// counted also when it found none (their mean is then
    /// (1 - P(covered)^64) / P(a first attempt is not covered)), it has the
    /// model's mean for f, the model's lost paths included;
    /// docs/ALGORITHM.md section 5.
    struct TargetedExit {
        glm::dvec3 point{0.0};
        double weight = 0;
    };
    std::optional<TargetedExit> sample_exit_point_toward(const glm::dvec3& target, double u_select,
                                                         glm::dvec3 u) const;

    /// World direction for lobe direction xi (|xi| < 1), and back.
    glm::dvec3 to_world(glm::dvec2 xi) const;
    glm::dvec2 to_xi(const glm::dvec3& omega) const;

    double intercepted_power() const { return aperture_.power; }  ///< P_A
    double zeroth_order_power() const { return p0_hat_; }         ///< P0_hat (B.16)
    double diffracted_ratio() const { return d_; }                ///< D (S3.1)
    double quality() const { return q_; }                         ///< Q (S3.2)
    /// P_j (S2.33) of every edge piece, in aperture().edges order.
    const std::vector<double>& edge_powers() const { return edge_power_; }

  private:
    /// A piece's specular component (see above); active when det > 0.
    struct SpecularProposal {
        glm::dvec2 center{0.0};            ///< xi_s
        double j[4] = {1, 0, 0, 1};        ///< J row-major: xi' = J (xi - xi_s)
        double inverse[4] = {1, 0, 0, 1};  ///< J^-1 row-major
        double det = 0;                    ///< |det J|
    };
    double mixture_pdf(glm::dvec2 xi) const;
    /// The exit point at `along` (0 at v - e/2, 1 at v + e/2) of piece e,
    /// pushed outward by u_push's share; empty if its projection is covered.
    std::optional<glm::dvec3> exit_point_on(const EdgePiece& e, double along, double u_push) const;
    /// The density of piece j's canonical draw at xi' (its zeta frame).
    double piece_pdf(std::size_t j, glm::dvec2 xi_shifted) const;

    Aperture aperture_;
    LobeSettings settings_;
    LobeSimd field_;  ///< the edges in SIMD form: eval's kernel
    std::vector<double> edge_power_;
    std::vector<double> edge_cdf_;     ///< edges.size() + 1 entries, P_j / sum P accumulated
    std::vector<double> exit_cdf_;     ///< the same over outline (non-crease) pieces; may be empty
    std::vector<double> alpha1_odds_;  ///< q_j
    std::vector<double>
        proposal_scale_;  ///< k L_j of the proposal (lobe.cpp, proposal_length), rad
    std::vector<SpecularProposal> specular_;
    double p0_hat_ = 0, d_ = 0, q_ = 0;
};

/// The whole-plane constant S_t(s) (t = 1, 2) of a piece whose mask is s
/// times wider in canonical space (s = mask_length / |e| >= 1), interpolated
/// in log s from lobe_tables.h; s beyond the table is clamped to its end.
double lobe_constant(int term, double mask_scale);

}  // namespace fsdiff::diffraction
