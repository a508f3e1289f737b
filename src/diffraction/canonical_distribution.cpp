#include "diffraction/canonical_distribution.h"

#include <algorithm>
#include <cmath>

#include "core/discrete_cdf.h"
#include "diffraction/lobe_tables.h"

namespace fsdiff::diffraction {

const CanonicalDistribution& CanonicalDistribution::get(int term) {
    static const CanonicalDistribution one(tables::kQuadrantCells1);
    static const CanonicalDistribution two(tables::kQuadrantCells2);
    return term == 1 ? one : two;
}

CanonicalDistribution::CanonicalDistribution(const float* cells) {
    n_ = tables::kCells;
    warp_ = tables::kWarp;
    extent_ = tables::kExtent;
    du_ = std::asinh(extent_ / warp_) / n_;
    const int n = n_;
    cell_p_.assign(static_cast<size_t>(n) * n, 0.0);
    cell_cdf_.assign(static_cast<size_t>(n) * (n + 1), 0.0);
    row_cdf_.assign(n + 1, 0.0);
    double total = 0.0;
    for (int i = 0; i < n * n; ++i)
        total += static_cast<double>(cells[i]);
    for (int iy = 0; iy < n; ++iy) {
        double row = 0.0;
        double* cdf = &cell_cdf_[static_cast<size_t>(iy) * (n + 1)];
        for (int ix = 0; ix < n; ++ix) {
            const double p = static_cast<double>(cells[iy * n + ix]) / total;
            cell_p_[static_cast<size_t>(iy) * n + ix] = p;
            row += p;
            cdf[ix + 1] = row;
        }
        for (int ix = 1; ix <= n; ++ix)
            cdf[ix] = row > 0.0 ? cdf[ix] / row : 0.0;
        row_cdf_[iy + 1] = row_cdf_[iy] + row;
    }
    row_cdf_[n] = 1.0;  // sum of probabilities, up to rounding
}

glm::dvec2 CanonicalDistribution::sample(glm::dvec2 u) const {
    // Signs from the leading halves of u, the rest rescaled (stays in [0, 1)).
    const double sx = u.x < 0.5 ? -1.0 : 1.0, sy = u.y < 0.5 ? -1.0 : 1.0;
    u.x = u.x < 0.5 ? 2.0 * u.x : 2.0 * u.x - 1.0;
    u.y = u.y < 0.5 ? 2.0 * u.y : 2.0 * u.y - 1.0;
    const int iy =
        static_cast<int>(find_cdf_bin(row_cdf_.data(), static_cast<std::size_t>(n_), u.y));
    const double row_lo = row_cdf_[iy], row_hi = row_cdf_[iy + 1];
    const double fy = std::clamp((u.y - row_lo) / (row_hi - row_lo), 0.0, 1.0);
    const double* cdf = &cell_cdf_[static_cast<size_t>(iy) * (n_ + 1)];
    const int ix = static_cast<int>(find_cdf_bin(cdf, static_cast<std::size_t>(n_), u.x));
    const double fx = std::clamp((u.x - cdf[ix]) / (cdf[ix + 1] - cdf[ix]), 0.0, 1.0);
    // Uniform in u inside the cell; the fractions of both searches are reused
    // (they are uniform on [0, 1) given the cell).
    const double ux = (ix + fx) * du_, uy = (iy + fy) * du_;
    return {sx * warp_ * std::sinh(ux), sy * warp_ * std::sinh(uy)};
}

double CanonicalDistribution::pdf(glm::dvec2 zeta) const {
    const double ax = std::abs(zeta.x), ay = std::abs(zeta.y);
    if (!(ax <= extent_ && ay <= extent_))
        return 0.0;
    const int ix = std::min(static_cast<int>(std::asinh(ax / warp_) / du_), n_ - 1);
    const int iy = std::min(static_cast<int>(std::asinh(ay / warp_) / du_), n_ - 1);
    const double p = cell_p_[static_cast<size_t>(iy) * n_ + ix];
    return p / (4.0 * du_ * du_) /
           (std::sqrt(warp_ * warp_ + ax * ax) * std::sqrt(warp_ * warp_ + ay * ay));
}

}  // namespace fsdiff::diffraction
