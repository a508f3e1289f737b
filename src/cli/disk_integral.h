// The integral of a lobe's g_xi over the unit disk of directions, by
// adaptive cubature: the true diffracted fraction that D estimates
// (diffraction/lobe.h), and what the mean Monte Carlo weight of the
// lobe's sampler converges to.
#pragma once

#include <cstddef>

#include "diffraction/lobe.h"

namespace fsdiff::cli {

struct DiskIntegral {
    double value = 0;             ///< int_{|xi|<1} g_xi d^2xi, dimensionless
    double error_estimate = 0;    ///< sum over cells of |fine - coarse rule|: an upper estimate
    std::size_t evaluations = 0;  ///< lobe evaluations used
    std::size_t cells = 0;        ///< cells of the final subdivision
};

/// In polar coordinates with radius r = r0 sinh(u), u uniform, r0 = 1 /
/// (k sigma) (the width of the beam's own spread), so that cells crowd
/// where the lobe varies fastest and still reach |xi| = 1. Each cell of
/// (u, theta) carries a 3 x 3 Gauss-Legendre rule and the same rule on its
/// four quarters; the quarters' sum is its value, their difference its
/// error. Starting from 32 x 64 cells, the cells of largest error are
/// split until the summed error is below 1e-3 of the value or about
/// 1e6 evaluations are spent (the estimate then says so).
DiskIntegral integrate_over_disk(const diffraction::Lobe& lobe);

}  // namespace fsdiff::cli
