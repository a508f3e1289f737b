// Sampling one edge's canonical density (docs/ALGORITHM.md section 5) from the
// tables of lobe_tables.h: term 1 is f1 = (1 - chi) alpha1^2, term 2 is
// f2 = (1 - chi) alpha2^2, each normalised over the table's square
// |zeta_x|, |zeta_y| <= kExtent (dimensionless canonical coordinates).
//
// The sampled density is piecewise constant in u = asinh(zeta / w) per axis
// (a cell of the table is picked with probability proportional to its
// integral, then u is uniform inside it, and the signs of zeta_x and
// zeta_y are uniform), so in zeta it is
//     p(zeta) = P_cell / (4 du^2) / (sqrt(w^2 + zeta_x^2) sqrt(w^2 + zeta_y^2)),
// exactly what pdf() returns; 0 outside the square. It approximates
// f / int f; the lobe's weights correct for the difference.
#pragma once

#include <vector>

#include "core/math.h"

namespace fsdiff::diffraction {

class CanonicalDistribution {
  public:
    /// term 1 (alpha1) or 2 (alpha2); built once per process (tables are static).
    static const CanonicalDistribution& get(int term);

    /// zeta from two uniforms in [0, 1).
    glm::dvec2 sample(glm::dvec2 u) const;
    /// The density of sample() per unit zeta-area.
    double pdf(glm::dvec2 zeta) const;
    /// Half-width of the covered square, kExtent.
    double extent() const { return extent_; }

  private:
    explicit CanonicalDistribution(const float* quadrant_cells);
    int n_ = 0;
    double warp_ = 1, extent_ = 0, du_ = 0;
    std::vector<double> row_cdf_;   ///< n + 1 entries, marginal over rows (iy)
    std::vector<double> cell_cdf_;  ///< n x (n + 1): conditional CDF within each row
    std::vector<double> cell_p_;    ///< n x n: probability of each cell (sums to 1)
};

}  // namespace fsdiff::diffraction
