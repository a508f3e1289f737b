// Quadrature over the xi plane for tests of the diffraction lobe: polar
// cells with radii warped as r = r_scale sinh(s), s uniform (fine near the
// centre, where the lobe's structure is, coarse in its 1/r^3 tails), and an
// adaptive Gauss-Legendre rule per cell (5 x 5 nodes; a cell is split into
// four until the two levels agree within the tolerance).
#pragma once

#include <functional>
#include <vector>

#include <glm/glm.hpp>

namespace fsdiff::test {

using PlaneFunction = std::function<double(const glm::dvec2&)>;

/// int f r dr dtheta over r in [r0, r1], theta in [t0, t1] (xi = r (cos, sin)).
double integrate_polar_cell(const PlaneFunction& f, double r0, double r1, double t0, double t1,
                            double abs_tol, int max_depth = 8);

/// The cell boundaries of a warped polar grid: n_r + 1 radii from 0 to r_max.
std::vector<double> warped_radii(double r_max, double r_scale, int n_r);

/// int f over the disk |xi| <= r_max on the warped grid (n_r x n_theta cells).
double integrate_disk(const PlaneFunction& f, double r_max, double r_scale, int n_r, int n_theta,
                      double abs_tol_per_cell, int max_depth = 8);

}  // namespace fsdiff::test
