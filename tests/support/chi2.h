// Chi-square goodness-of-fit test for samplers of directions on the unit
// sphere: does sampler() draw directions with density pdf()?
//
// The sphere is cut into theta_bins x phi_bins cells, uniform in cos(theta) in
// [-1, 1] and phi in [0, 2 pi) (so cells have equal solid angle, 4 pi / cells).
// Expected counts are sample_count times the integral of pdf() over each cell
// (adaptive Gauss-Legendre quadrature in double); one more cell holds the
// samples the sampler rejected (returned nullopt), expected
// sample_count * (1 - integral over the sphere), so a sampler that drops the
// wrong fraction of samples fails too. Cells expecting fewer than 5 samples
// are pooled into one.
//
// Units: pdf() is a solid-angle density in sr^-1 over the full sphere.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "core/math.h"
#include "core/rng.h"

namespace fsdiff {

struct Chi2Result {
    /// False on any hard failure (see chi2_test_sphere) or when p < threshold.
    bool passed = false;
    /// Probability of a chi-square statistic at least this large under the
    /// null hypothesis; NaN when the test stopped before computing it.
    double p_value = std::numeric_limits<double>::quiet_NaN();
    /// Integral of pdf() over the sphere; NaN when not computed.
    double pdf_integral = std::numeric_limits<double>::quiet_NaN();
    double chi2 = 0.0;         ///< the statistic, sum (observed - expected)^2 / expected
    int dof = 0;               ///< cells after pooling, minus 1
    double threshold = 0.0;    ///< Sidak-corrected per-test significance level
    int rejected_samples = 0;  ///< how often the sampler returned nullopt
    std::string reason;        ///< empty when passed; otherwise why not
};

using DirectionSampler = std::function<std::optional<vec3>(Rng&)>;
using DirectionPdf = std::function<double(const vec3&)>;

/// Runs the test with `sample_count` samples drawn from one Rng(seed, 0)
/// stream (deterministic). `alpha` is the family-wise significance level of
/// the `test_count` tests the caller runs; this one rejects when
/// p < sidak_threshold(alpha, test_count).
///
/// Hard failures (passed = false, p_value possibly NaN, reason set):
/// invalid arguments (theta_bins must be even, so that the horizon
/// cos(theta) = 0 is a cell edge: many pdfs are discontinuous there); pdf()
/// negative or not finite anywhere it is evaluated; integral of pdf() over
/// the sphere > 1 + 1e-3; a sample that is not finite or not of unit length
/// (|len - 1| > 1e-3); a sample where pdf() == 0; samples in a cell where
/// the pdf integrates to exactly 0; fewer than 2 cells after pooling.
Chi2Result chi2_test_sphere(const DirectionSampler& sampler, const DirectionPdf& pdf,
                            int sample_count, int theta_bins, int phi_bins, double alpha,
                            int test_count, std::uint64_t seed);

/// Integral of f over the unit sphere (solid angle measure), as the sum over
/// theta_bins x phi_bins cells (uniform in cos(theta) and phi) of adaptive
/// 2D Gauss-Legendre quadrature: a cell is split into quadrants until the
/// two levels agree within max(cell_tolerance, 1e-6 * |integral|). Use an
/// even theta_bins when f is discontinuous at the horizon, and cells smaller
/// than the narrowest feature of f (a lobe that falls between all nodes of a
/// cell is missed). Directions passed to f are unit vectors (to float precision).
double integrate_sphere(const std::function<double(const vec3&)>& f, int theta_bins, int phi_bins,
                        double cell_tolerance = 1e-10);

/// Regularised lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a),
/// a > 0, x >= 0 (NaN otherwise); series for x < a + 1, continued fraction
/// otherwise; relative accuracy ~1e-13.
double regularized_gamma_p(double a, double x);
/// Q(a, x) = 1 - P(a, x), computed directly (accurate in the upper tail).
double regularized_gamma_q(double a, double x);
/// CDF of the chi-square distribution with `dof` > 0 degrees of freedom: P(dof / 2, x / 2).
double chi2_cdf(double x, double dof);

}  // namespace fsdiff
