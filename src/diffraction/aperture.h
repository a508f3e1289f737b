// The aperture of one interaction: the obstacle inside a Gaussian beam's
// footprint, projected on the plane orthogonal to the beam, with the
// silhouette edges that carry the diffracted field cut into pieces small
// enough for the piecewise-linear approximation (docs/ALGORITHM.md section 3),
// and the exact integrals of the beam over the faces (beam_moments.h).
//
// Pure geometry and arithmetic: no Embree, no scene. Input triangles are in
// world coordinates (m) and are moved to coordinates local to the beam point
// p before anything else, so no phase is ever formed from world positions.
//
// Frame: (t, b, d) right-handed, d the beam direction (the direction the
// arriving path segment travels). A point x projects to
// q = (t.(x-p), b.(x-p)) with depth z = d.(x-p), metres.
// Beam amplitude (unit power): phi(q) = exp(-|q|^2 / (4 sigma^2)) / sqrt(2 pi sigma^2), m^-1.
// Edge-piece amplitudes are phi(u), real: the depth phase exp(i k c(xi) z) of
// edge_wave.h depends on the direction and is integrated along each edge
// exactly (the seed's S1.13 writes exp(-i k z) into the vertex amplitudes:
// docs/DIFFRACTION.md says why fsdiff does not). Unlike the paper's
// reference code we do not attenuate by exp(-z^2/(4 sigma^2)): the beam's
// profile does not change over the obstacle's depth in the model of S1.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <vector>

#include "core/footprint_triangle.h"
#include "diffraction/edge_wave.h"

namespace fsdiff::diffraction {

/// The obstacle as the aperture takes it (core/footprint_triangle.h).
using fsdiff::FootprintTriangle;

struct Beam {
    glm::dvec3 p{0.0};            ///< interaction point, world, m
    glm::dvec3 d{0.0, 0.0, 1.0};  ///< unit direction of travel
    double wavelength_m = 0;      ///< m, > 0: set by the caller (no default of its own)
    double sigma_m = 0;           ///< std. dev. of the intensity profile, m, > 0
    double k() const { return kTwoPiD / wavelength_m; }  ///< rad/m
};

struct ApertureSettings {
    double footprint_sigmas = 3.0;  ///< R_f / sigma
    /// PLA: the part of a silhouette edge within R_f + sigma is cut
    /// into equal pieces of at most this many sigma, each with the beam's
    /// amplitude at its ends and linear in between.
    double max_edge_over_sigma = 1.0;
    /// At most 2^max_subdivision_depth pieces per edge (a cap on work per
    /// footprint: an edge's part within R_f + sigma is at most 2 (R_f + sigma) long).
    int max_subdivision_depth = 5;
    /// An edge between two front faces whose depth gradients differ by more
    /// than this (dimensionless) is a crease and emitted once per face; below
    /// it the pair would cancel to a relative ~|xi| |dg| / 2 and is dropped.
    double crease_slope_tolerance = 0.02;
};

/// A projected front face within R_f + sigma of the beam point, whole (faces are
/// not subdivided: the edge pieces carry the PLA, beam_moments.h the
/// integrals), for the exit-point test.
struct ProjectedTriangle {
    std::array<glm::dvec2, 3> u;  ///< vertices in the aperture plane, m
    double area = 0;              ///< |S|, m^2
};

struct Aperture {
    glm::dvec3 p{0.0};                              ///< the beam point, world, m
    glm::dvec3 t{1, 0, 0}, b{0, 1, 0}, d{0, 0, 1};  ///< the frame, world vectors
    double k = 0, sigma = 0;                        ///< rad/m, m
    double footprint_radius = 0;                    ///< R_f, m
    std::vector<ProjectedTriangle> triangles;       ///< front faces within R_f + sigma
    std::vector<EdgePiece> edges;  ///< silhouette (and crease) pieces, oriented outwards
    /// Power the obstacle intercepts within R_f + sigma (aperture.cpp),
    /// P_A = sum_t int |phi|^2 over the projected faces (S2.32, exact rather
    /// than the PLA's); unit-power beam, dimensionless.
    double power = 0;
    /// psi(0) = (k / 2 pi) sum_t int phi (B.2), m^-1 * m^2 * m^-1 = dimensionless.
    cdouble psi0 = 0;
    /// Second moment M = sum_t int q q^T phi d^2q (m^3), row-major [xx, xy, yx, yy].
    std::array<cdouble, 4> second_moment{};
    /// Inverse covariance of the 0th-order peak, Sigma0^-1 = 2 k^2 Re(M / int phi)
    /// (B.3, B.4 with grad psi(0) ~ 0), row-major, dimensionless (xi is).
    std::array<double, 4> inverse_peak_covariance{};
    bool empty() const { return edges.empty(); }
};

/// Builds the aperture of the obstacle `triangles` for `beam`. Degenerate
/// (zero-area, non-finite) triangles are skipped; triangles wholly beyond
/// R_f + sigma contribute nothing. Empty when no silhouette edge comes
/// within R_f + sigma.
Aperture build_aperture(const std::vector<FootprintTriangle>& triangles, const Beam& beam,
                        const ApertureSettings& settings = {});

/// The part [s0, s1] (0 <= s0 < s1 <= 1) of the segment a + s (b - a) inside
/// the disc |q| <= r; false if none (or a == b).
bool clip_segment_to_disk(glm::dvec2 a, glm::dvec2 b, double r, double& s0, double& s1);

/// The orthonormal frame (t, b) for beam direction d (continuous away from d.z = 0).
void beam_frame(const glm::dvec3& d, glm::dvec3& t, glm::dvec3& b);

/// psi_hat(xi) = sum_j psi_hat_j(xi): the diffracted field without its 0th order.
cdouble lobe_field(const Aperture& aperture, glm::dvec2 xi);
/// g_xi(xi) = |psi_hat(xi)|^2 / P_A per unit xi-area; 0 for |xi| >= 1 (evanescent) and for an empty
/// aperture.
double lobe_density_xi(const Aperture& aperture, glm::dvec2 xi);

}  // namespace fsdiff::diffraction
