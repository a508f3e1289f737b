// Edge-diffracted waves (supplemental of Steinberg et al. 2024, S2.16-S2.26).
//
// Frame and units. Everything is in the lobe frame (t, b, d) of the beam,
// local to the interaction point p: a point x projects to q = (t.(x-p),
// b.(x-p)) in metres. xi = (omega.t, omega.b) are the direction cosines of
// the outgoing direction omega (dimensionless, |xi| < 1 propagates).
// k = 2 pi / lambda in rad/m.
//
// One silhouette edge j (a straight piece of the projected obstacle's
// boundary) has midpoint v, edge vector e (m) oriented so that its outward
// normal m = (e_y, -e_x) / |e| points away from the obstacle, and the
// complex beam amplitudes a at v - e/2 and b at v + e/2 (unit power
// normalisation, m^-1). Its canonical coordinates are (S2.18, S2.22)
//     zeta = (k e.xi, k |e| m.xi),   so |zeta| = k |e| |xi|,
// and its far-field amplitude per unit xi-area, without the 1/R of S2.19
// (which cancels against the lobe's normalisation), is
//     psi_j(xi) = k |e|^2 exp(-i k xi.v) [(a - b) alpha1(zeta) + i (a + b)/2 alpha2(zeta)]
// with (S2.20, S2.21), sinc(x) = sin(x)/x,
//     alpha1(zeta) = zeta_y / (2 pi |zeta|^2 zeta_x) (cos(zeta_x/2) - sinc(zeta_x/2))
//     alpha2(zeta) = zeta_y / (2 pi |zeta|^2) sinc(zeta_x/2).
//
// Depth phase. The beam travels along +d with constant phase on the
// aperture plane, so a point at depth z (m, positive downstream) carries
// exp(+i k z), and the outgoing kernel exp(-i k omega.x) gives a point
// q + z d of the obstacle the phase -k (xi.q - c z), c = 1 - cos(theta_o)
// = 1 - sqrt(1 - |xi|^2) (docs/DIFFRACTION.md: the seed's exp(-i k z) has
// the opposite sign). On a planar face z = z_v + g.(q - v), so the face's
// transform is exp(i k c z_v) times the transform of its projection at the
// shifted direction xi' = xi - c g, exactly; applying the divergence
// theorem (S2.9) with xi' instead of xi, every edge of the face is the edge
// wave of the flat case evaluated at xi', with the phase k (c z_v - xi.v):
//     psi_j(xi) = k |e|^2 exp(i k (c z_v - xi.v)) [(a - b) alpha1(zeta') + i (a + b)/2
//     alpha2(zeta')], zeta' = (k e.xi', k |e| m.xi').
// a and b are then the beam amplitudes without any depth phase. Forward
// (xi -> 0) c -> |xi|^2 / 2 and the depth drops out: the edge casts the
// shadow of its projection. An edge between two front faces of different
// slope no longer cancels, and is emitted once for each face.
//
// The 0th-order part is removed by the mask sqrt(1 - chi), chi = exp(-|zeta|^2/6)
// (S2.23-S2.26), evaluated for the *geometric* edge the piece was cut from:
// its canonical radius is |zeta| * (mask_length / |e|). A sloped face has a
// second stationary direction, xi' = 0 (its specular direction, forward when
// the face is inclined by more than 45 degrees), where the divergence
// theorem's 1/|xi'|^2 diverges; that peak is the face's reflection, which
// the surface's BSDF renders, so it is masked as well:
//     mask = sqrt(1 - max(chi(s |zeta|), chi(s |zeta'|))),
// which is the single mask wherever zeta' ~ zeta (near the forward direction). A mask per piece
// would widen with every subdivision and remove real diffracted light
// (docs/ALGORITHM.md section 4), so a piece carries the length of its parent.
//
// Numerics: alpha1 and alpha2 diverge like 1/|zeta| at zeta = 0 while the
// mask vanishes like |zeta|; the products are evaluated as one expression
// and are finite everywhere (0 at zeta = 0 exactly, where the limit depends
// on the direction). (cos(x/2) - sinc(x/2)) / x is a series for small x.
#pragma once

#include <complex>

#include "core/math.h"

namespace fsdiff::diffraction {

using cdouble = std::complex<double>;

/// One straight piece of the obstacle's projected boundary, lobe frame.
struct EdgePiece {
    glm::dvec2 v{0.0};         ///< midpoint, m
    glm::dvec2 e{0.0};         ///< edge vector, m; outward normal (e_y, -e_x)/|e|
    cdouble a{0.0}, b{0.0};    ///< beam amplitude at v - e/2 and v + e/2, m^-1
    double mask_length = 0.0;  ///< length of the geometric edge it was cut from, m (>= |e|)
    double z = 0.0;            ///< depth d.(x - p) of the midpoint, m
    /// Depth gradient of the face the piece bounds, z = z_v + g.(q - v) on
    /// the face (dimensionless; 0 for a face orthogonal to d).
    glm::dvec2 g{0.0};
    /// A crease between two front faces (emitted once per face): it lies
    /// inside the projected obstacle, so no diffracted ray starts there.
    bool crease = false;
};

/// c(xi) = 1 - sqrt(1 - |xi|^2) without cancellation (|xi|^2 / 2 for small
/// |xi|); continued as |xi|^2 for |xi| >= 1, where nothing propagates.
double depth_phase_factor(glm::dvec2 xi);

/// (cos(x/2) - sinc(x/2)) / x, odd in x, -x/12 + x^3/480 - ... near 0.
double cos_minus_sinc_over_x(double x);
/// sinc(x) = sin(x) / x, 1 at 0.
double sinc(double x);

/// alpha1 and alpha2 without the mask (S2.20, S2.21); infinite at zeta = 0.
double alpha1(double zx, double zy);
double alpha2(double zx, double zy);

struct MaskedAlphas {
    double alpha1 = 0.0;  ///< sqrt(1 - chi(s |zeta|)) alpha1(zeta)
    double alpha2 = 0.0;  ///< sqrt(1 - chi(s |zeta|)) alpha2(zeta)
};
/// The masked auxiliary functions at canonical point zeta, with the mask
/// evaluated at canonical radius mask_scale * |zeta| (mask_scale >= 1 for a
/// piece of a longer edge, 1 for a whole edge). Finite for all finite input.
MaskedAlphas masked_alphas(double zx, double zy, double mask_scale = 1.0);
/// The same at the face-shifted canonical point zeta' = (zx, zy) of a sloped
/// face, with the mask max(chi(s |zeta|), chi(s |zeta'|)) of both peaks;
/// direct_radius = |zeta| is the canonical radius of the true direction.
MaskedAlphas masked_alphas_sloped(double zx, double zy, double mask_scale, double direct_radius);

/// psi_hat_j(xi): the edge's far-field amplitude with its 0th order removed
/// (|psi|^2 per unit xi-area integrates to power; for a unit-power beam a
/// dimensionless fraction). k in rad/m. remove_zeroth_order = false gives
/// psi_j of S2.19 itself (infinite at xi = 0), for tests.
cdouble edge_wave(const EdgePiece& edge, glm::dvec2 xi, double k, bool remove_zeroth_order = true);

}  // namespace fsdiff::diffraction
