// Picking a bin of a discrete distribution from its cumulative table.
#pragma once

#include <algorithm>
#include <cstddef>

namespace fsdiff {

/// For cdf[0..n] non-decreasing with cdf[0] = 0 and cdf[n] = 1 (n >= 1 bins),
/// the bin i with cdf[i] <= x < cdf[i + 1] for x in [0, 1), never an empty
/// bin (x at or above the top, by rounding, takes the last non-empty one).
inline std::size_t find_cdf_bin(const double* cdf, std::size_t n, double x) {
    const double* it = std::upper_bound(cdf, cdf + n + 1, x);
    std::size_t i = it == cdf ? 0 : static_cast<std::size_t>(it - cdf) - 1;
    i = std::min(i, n - 1);
    while (i > 0 && !(cdf[i + 1] > cdf[i]))
        --i;
    return i;
}

}  // namespace fsdiff
