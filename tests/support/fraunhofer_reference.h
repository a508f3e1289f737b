// Independent reference for the exact Fraunhofer integral of a Gaussian beam
// over a projected obstacle, for tests of the closed-form edge-wave lobe
// (src/diffraction/). It shares no code with src/diffraction/ (nor with
// src/core/), so that a mistake there cannot hide in the reference: plain
// double precision, brute-force quadrature, and a closed form for
// rectangles through a Faddeeva function implemented here.
//
// Conventions (docs/ALGORITHM.md section 2, VERIFICATION.md reference 1):
// - The beam meets the interaction point p travelling along the unit vector
//   d. t and b are unit vectors with t, b, d orthonormal (right-handed in
//   fsdiff; the reference does not depend on the handedness, because only
//   the projections onto t and b and the depth along d enter).
// - Everything is computed local to p: a world point x maps to
//   q = (t.(x - p), b.(x - p)) (metres, the aperture plane) and depth
//   z = d.(x - p) (metres, positive downstream). p is subtracted from every
//   vertex first; no world-space phase is ever formed.
// - lambda = wavelength (m), k = 2 pi / lambda (rad/m), sigma = beam width
//   (m, standard deviation of the *intensity* profile). Beam amplitude, unit
//   power:  phi(q) = exp(-|q|^2 / (4 sigma^2)) / sqrt(2 pi sigma^2),
//   so that the integral of |phi|^2 over the plane is 1.
// - xi = (omega.t, omega.b) are the direction cosines of the outgoing
//   direction omega (dimensionless), cos(theta_o) = omega.d = sqrt(1 - |xi|^2).
//   The incident beam has constant phase on the aperture plane z = 0 and
//   travels along +d, so at depth z it carries exp(+i k z); the far-field
//   kernel is exp(-i k omega.x). A point x = q + z d of the obstacle thus
//   enters with the phase k (z - omega.x) = -k (xi.q - c z), c = 1 - cos(theta_o).
//   The far field per unit xi-area is
//       psi(xi) = (k / 2 pi) sum_T int_T phi(q) exp(-i k (xi.q - c(xi) z_T(q))) d^2q
//   over the projections T of the front faces, z_T the (linear) depth of
//   that face. |psi|^2 is the intensity per unit xi-area (W per unit incident
//   power). For |xi| >= 1 (evanescent) c is continued as |xi|^2 (continuous
//   at |xi| = 1); flat obstacles (constant z) do not depend on c in
//   magnitude, and for them Plancherel holds with this (k / 2 pi) factor:
//       int_{R^2} |psi|^2 d^2xi = int_A |phi|^2 d^2q = P_A,
//   the power the obstacle intercepts. (Substitute kappa = k xi: the plain
//   Fourier transform F(kappa) = int f e^{-i kappa.q} satisfies
//   int |F|^2 d^2kappa = (2 pi)^2 int |f|^2, and d^2kappa = k^2 d^2xi.)
//   This is not the seed's S1.13, which writes the depth phase as
//   exp(-i k z): that sign disagrees with the seed's own kernel and sends
//   the pattern of a face with depth gradient g to xi = -g (docs/DIFFRACTION.md).
// - Only front faces (geometric normal n = (v1 - v0) x (v2 - v0) with
//   n.d < 0) are integrated; their projections must not overlap (plates,
//   convex solids: the caller's responsibility, not checked). phi is *not*
//   attenuated by exp(-z^2 / (4 sigma^2)) (the beam profile is that of the
//   aperture plane). Consequence: a planar face z = z0 + g.q has the pattern
//   psi(xi) = exp(i k c z0) psi_flat(xi - c(xi) g) of its projection at depth
//   0: forward (c -> 0) it casts the shadow of its projection, and the depth
//   matters more at wider angles (tested for a plate tilted by 60 degrees).
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace fsdiff::test {

/// c(xi) = 1 - sqrt(1 - |xi|^2) for |xi| <= 1 (computed without
/// cancellation), |xi|^2 beyond: the depth-phase factor of the conventions above.
double depth_phase_factor(const glm::dvec2& xi);

/// One planar triangle of the obstacle, world coordinates (m). The winding
/// defines the geometric normal n = (v[1] - v[0]) x (v[2] - v[0]).
struct ReferenceTriangle {
    glm::dvec3 v[3];
};

/// A front face projected on the aperture plane, local to p.
struct ProjectedTriangle {
    glm::dvec2 q[3];     ///< projected vertices (m), in the order given
    double z[3];         ///< depths d.(v - p) of the vertices (m)
    glm::dvec2 grad_z;   ///< depth gradient: z(q) = z[0] + grad_z.(q - q[0]), dimensionless
    double area_m2 = 0;  ///< area of the projection (m^2, positive)

    /// Depth of the face at the aperture-plane point q (m); exact (the face is planar).
    double depth(const glm::dvec2& qq) const;
};

/// The projected obstacle and the beam it is seen by.
struct ReferenceAperture {
    double wavelength_m = 0;
    double k = 0;                              ///< 2 pi / wavelength_m (rad/m)
    double sigma_m = 0;                        ///< beam width (m)
    std::vector<ProjectedTriangle> triangles;  ///< front faces only
    std::size_t back_faces = 0;                ///< triangles dropped because n.d > 0
    std::size_t degenerate = 0;  ///< dropped: zero or non-finite normal, or seen edge-on
};

/// Projects triangles onto the aperture plane of the beam (p, d, t, b).
/// Keeps front faces (n.d < 0). Drops back faces (n.d > 0), triangles with a
/// zero or non-finite normal, and triangles seen edge-on, |n.d| <= 1e-12 |n|
/// (their projected area is below 1e-12 of their area, so they contribute at
/// most that fraction of their area times max|phi|; keeping them would make
/// the depth gradient, hence the quadrature effort, unbounded).
/// Throws std::invalid_argument unless d, t, b are orthonormal to 1e-9 and
/// wavelength_m, sigma_m are positive and finite.
ReferenceAperture make_reference_aperture(const std::vector<ReferenceTriangle>& triangles,
                                          const glm::dvec3& p, const glm::dvec3& d,
                                          const glm::dvec3& t, const glm::dvec3& b,
                                          double wavelength_m, double sigma_m);

/// Quadrature controls. Each projected triangle is first split into four
/// similar half-size triangles while its diameter exceeds max_piece_sigmas *
/// sigma (dropping pieces wholly beyond the clip radius), then each piece is
/// cut uniformly into m^2 similar triangles, m = ceil(h / h_max), with
///     h_max = min(max_piece_sigmas * sigma, max_phase_rad / |K|),
/// K = k (xi - c grad_z) the spatial frequency of the integrand on that face
/// (rad/m; the depth plane adds -k c grad_z to k xi). Each piece is integrated
/// by an order x order Gauss-Legendre rule on the Duffy-collapsed square
/// (q = a + u (b - a) + u v (c - b), dq = 2 |S| u du dv), summed with
/// compensated (Neumaier) summation.
/// Clipping: pieces wholly farther than R = clip_radius_sigmas * sigma from
/// the beam axis are dropped. Since |phi| = exp(-|q|^2/(4 sigma^2)) / sqrt(2 pi sigma^2),
/// the dropped part of psi is at most exp(-R^2 / (4 sigma^2)) times
/// psi_plane(0) = (k / 2 pi) 2 sqrt(2 pi) sigma, the psi(0) of an
/// unobstructed plane: exp(-36) = 2.3e-16 of it at the default R = 12 sigma
/// (and exp(-R^2 / (2 sigma^2)) = 5e-32 of the power).
/// Invalid options (orders outside the ranges below, non-positive sizes)
/// make psi(), psi_with_error() and power() throw std::invalid_argument.
struct QuadratureOptions {
    int order = 32;                 ///< Gauss-Legendre points per direction, 2..64
    int coarse_order = 24;          ///< for the error estimate, 1..order-1
    double max_phase_rad = 40.0;    ///< max |K| h per piece (rad)
    double max_piece_sigmas = 2.0;  ///< max h / sigma per piece
    double clip_radius_sigmas = 12.0;
    std::size_t max_pieces = std::size_t(1) << 22;  ///< per call; exceeded -> std::runtime_error
};

struct PsiEstimate {
    std::complex<double> value;  ///< psi(xi) at options.order (dimensionless)
    /// Estimated bound on |value - exact|: |value - value at coarse_order|
    /// (a bound on the coarse result, so pessimistic for the fine one) plus
    /// the clipping bound above if any piece was clipped, plus 16 eps times
    /// the integral of |integrand| (rounding).
    double error_estimate = 0;
    std::size_t pieces = 0;  ///< number of pieces integrated
};

/// psi(xi) of the aperture (see the conventions above; dimensionless), by
/// quadrature. Accuracy at the defaults, measured in
/// fraunhofer_reference_test.cpp against the closed form for rectangles
/// (sigma = 25 lambda; k |xi - c grad_z| times the triangle size up to
/// ~850 rad): error 3e-15 of max|psi| with exactly representable vertices;
/// at |xi| = 0.6-0.95 behind a 4 sigma square (|psi| ~1e-6 of max|psi|)
/// the error is ~1e-15 absolute, below 3e-11 of the local |psi|.
/// Cost: ~1600 integrand evaluations per piece; ~1 ms per xi for a plate of
/// ~1.5 sigma at |xi| <= 0.3, ~50 ms at k |K| size ~ 600 rad.
/// Not included in any estimate: the rounding of the input coordinates
/// themselves. A vertex at distance r from p is known to ~eps r, i.e. a
/// phase of ~k eps r (6e-14 rad at r = 2 sigma = 50 lambda, 1e-12 rad at
/// r = 1000 lambda): the triangles are a slightly different obstacle than the
/// one intended (measured: 1.4e-14 of max|psi| for a plate in a rotated
/// frame). Keep p near the obstacle, or the coordinates exactly
/// representable, when comparing with a closed form below that level.
std::complex<double> psi(const ReferenceAperture& aperture, const glm::dvec2& xi,
                         const QuadratureOptions& options = {});

/// psi(xi) with an error estimate (costs 1 + (coarse_order / order)^2 = 1.56
/// times psi() at the defaults).
PsiEstimate psi_with_error(const ReferenceAperture& aperture, const glm::dvec2& xi,
                           const QuadratureOptions& options = {});

/// P_A = int_A |phi|^2 d^2q, the fraction of the beam's power that the
/// projected obstacle intercepts (dimensionless, in [0, 1]), by quadrature
/// with the same subdivision (the phase criterion does not apply).
/// Relative accuracy ~1e-14; clipping error at most exp(-R^2 / (2 sigma^2)).
double power(const ReferenceAperture& aperture, const QuadratureOptions& options = {});

/// Closed form of psi(xi) for the axis-aligned rectangle [x0, x1] x [y0, y1]
/// of the aperture plane (m, local to p) at constant depth z0 (m), i.e. a
/// flat plate facing the beam:
///     psi = (k / 2 pi) exp(i k c(xi) z0) / sqrt(2 pi sigma^2) I(x0, x1, k xi_x) I(y0, y1, k xi_y),
///     I(a, c, kappa) = int_a^c exp(-x^2 / (4 sigma^2) - i kappa x) dx
/// (an oriented integral: swapping a and c flips the sign). Each I is a
/// difference of erfc of complex argument, evaluated through faddeeva_w at
/// arguments in the closed upper half plane only, so nothing overflows for
/// any k xi sigma (exp(kappa^2 sigma^2) is never formed). Error of each
/// factor ~1e-15 of its magnitude scale, except for the cancellation of a
/// narrow interval (relative error ~eps sigma / (c - a)). Throws
/// std::invalid_argument unless k and sigma are positive and finite.
std::complex<double> psi_rectangle(double x0, double x1, double y0, double y1, double z0, double k,
                                   double sigma, const glm::dvec2& xi);

/// The Faddeeva function w(z) = exp(-z^2) erfc(-i z), for all complex z.
/// Im z >= 0: Weideman's rational approximation (SIAM J. Numer. Anal. 31,
/// 1994) with N = 40 terms, coefficients computed on first use; relative
/// error ~1e-15 everywhere in the closed upper half plane, any |z| (no
/// overflow: |w| <= 1 there). Im z < 0: w(z) = 2 exp(-z^2) - w(-z), where
/// |exp(-z^2)| = exp(Im(z)^2 - Re(z)^2); the result is +-inf only where
/// |w(z)| itself exceeds the double range, and the absolute error is then
/// dominated by the conditioning of exp(-z^2) (relative error ~eps |z|^2).
std::complex<double> faddeeva_w(std::complex<double> z);

}  // namespace fsdiff::test
