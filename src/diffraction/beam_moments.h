// Exact moments of the Gaussian beam over a projected triangle, clipped to
// the footprint disc: the integrals behind P_A (S2.32), psi(0) (B.2) and the
// 0th-order peak's curvature (B.3, B.4) of aperture.h.
//
// Frame and units: the aperture plane of aperture.h, origin at the beam
// point, q in metres. phi(q) = exp(-|q|^2 / (4 sigma^2)) / sqrt(2 pi sigma^2)
// (m^-1, unit power), the true Gaussian, not its piecewise-linear
// approximation: these integrals need no subdivision, so a face whose
// interior carries no edge is never cut (the PLA is kept for the edge
// waves, where the seed's closed forms need it).
//
// Method: the triangle is the signed sum of the fans (0, A, B) over its
// directed edges. In polar coordinates about the beam point the radial
// integrals are closed forms G(r); where the edge A -> B lies outside the
// disc the fan is cut by the circle and contributes G(R) times a closed-form
// angular integral; where it lies inside, the angle is traded for the edge
// parameter t (d theta = (A x B) / |u(t)|^2 dt), and G(r) / r^2 is smooth in t
// on the scale of sigma: 8-point Gauss-Legendre on pieces of at most
// 2 sigma is within 1e-9 (relative) of a polar quadrature (tested).
#pragma once

#include <array>
#include <vector>

#include "core/math.h"

namespace fsdiff::diffraction {

struct BeamMoments {
    double power = 0.0;      ///< int |phi|^2 d^2q, dimensionless (unit-power beam)
    double amplitude = 0.0;  ///< int phi d^2q, m
    /// int q q^T phi d^2q, m^3, row-major [xx, xy, yx, yy].
    std::array<double, 4> second_moment{};
};

/// The moments over a set of projected triangles (either orientation),
/// each intersected with the disc |q| <= radius, summed; sigma > 0 and
/// radius > 0 in metres. An edge that two triangles share, walked in
/// opposite directions (neighbours on a mesh, bitwise equal endpoints), adds
/// two equal and opposite fans: such pairs are cancelled before anything is
/// integrated, so a finely meshed face costs what its outline costs.
class FaceMoments {
  public:
    FaceMoments(double sigma, double radius);
    void add_triangle(const std::array<glm::dvec2, 3>& u);
    /// Integrates the edges that do not cancel.
    BeamMoments total();

  private:
    struct Edge {
        glm::dvec2 a, b;  ///< a before b lexicographically
        int weight;       ///< net count of a -> b fans, orientation included
    };
    double sigma_, radius_;
    std::vector<Edge> edges_;
};

/// The moments over the one triangle u.
BeamMoments triangle_moments(const std::array<glm::dvec2, 3>& u, double sigma, double radius);

}  // namespace fsdiff::diffraction
