// A Cauchy density truncated to an interval, sampled by inversion: the
// proposals that aim at a point along an edge (diffraction/lobe.cpp's
// exit points aimed at a target, render/edge_connection.cpp).
#pragma once

#include <algorithm>
#include <cmath>

namespace fsdiff {

/// Scale gamma around c, truncated to [lo, hi] (any unit).
struct TruncatedCauchy {
    double c = 0, gamma = 1, lo = 0, hi = 0;
    double atan_lo = 0;
    double mass = 0;  ///< pi times the untruncated density's probability of [lo, hi]

    /// False (and mass ~ 0) when [lo, hi] holds too little of the density.
    bool init(double center, double scale, double low, double high) {
        c = center;
        gamma = scale;
        lo = low;
        hi = high;
        atan_lo = std::atan((lo - c) / gamma);
        mass = std::atan((hi - c) / gamma) - atan_lo;
        return mass > 1e-9;
    }
    /// The point of uniform number u in [0, 1).
    double sample(double u) const {
        return std::clamp(c + gamma * std::tan(atan_lo + u * mass), lo, hi);
    }
    /// Density per unit length at x (0 outside [lo, hi]).
    double pdf(double x) const {
        if (!(x >= lo && x <= hi))
            return 0.0;
        const double v = (x - c) / gamma;
        return 1.0 / (gamma * (1.0 + v * v) * mass);
    }
};

}  // namespace fsdiff
