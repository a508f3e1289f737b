// Statistics helpers for the statistical tests (double precision throughout).
//
// All p-values are two-sided and lie in [0, 1]. A test "rejects" when
// p < threshold; when a test file runs m independent tests at family-wise
// level alpha, use sidak_threshold(alpha, m) as the per-test threshold.
#pragma once

#include <cstdint>
#include <limits>

namespace fsdiff {

/// Running mean and variance of a stream of doubles (Welford's update; Chan
/// et al.'s formula for merge), numerically stable for long streams whose
/// mean is large compared to their spread: values are accumulated relative to
/// the first one, so rounding errors scale with the spread, not the mean.
class RunningStats {
  public:
    void add(double x);
    /// Combines with statistics of another, disjoint stream (e.g. one per
    /// thread); the result equals adding all values to one accumulator.
    void merge(const RunningStats& other);

    std::int64_t count() const { return n_; }
    /// Sample mean; 0 when empty.
    double mean() const { return shift_ + mean_; }
    /// Unbiased sample variance (divides by n - 1); 0 when n < 2.
    double variance() const;
    double std_dev() const;
    /// Standard error of the mean, sqrt(variance / n); 0 when n < 2.
    double std_error() const;
    /// Extremes of the values added; +inf / -inf when empty.
    double min() const { return min_; }
    double max() const { return max_; }

  private:
    std::int64_t n_ = 0;
    double shift_ = 0.0;  // the first value; mean_ and m2_ are of x - shift_
    double mean_ = 0.0;
    double m2_ = 0.0;  // sum of squared deviations from the mean
    double min_ = std::numeric_limits<double>::infinity();
    double max_ = -std::numeric_limits<double>::infinity();
};

struct TTestResult {
    double t = 0.0;        ///< the t statistic (sign: first sample minus reference)
    double dof = 0.0;      ///< degrees of freedom (non-integer for Welch)
    double p_value = 1.0;  ///< two-sided: P(|T| >= |t|) under the null hypothesis
};

/// Student's one-sample t-test of H0: the population mean equals `mu`.
/// Exact when the values are i.i.d. normal; for other distributions it relies
/// on the central limit theorem, so use it on means of many samples (or on
/// many samples directly, n in the hundreds or more, for heavy tails).
/// Requires s.count() >= 2 (throws std::invalid_argument otherwise).
/// Zero sample variance: p = 1 if mean == mu exactly, else p = 0; a
/// deterministic estimator should be compared with a tolerance instead.
TTestResult t_test(const RunningStats& s, double mu);

/// Welch's two-sample t-test of H0: both populations have the same mean
/// (variances may differ; Welch-Satterthwaite degrees of freedom). t is
/// (mean_a - mean_b) / standard error. Requires both counts >= 2 (throws
/// std::invalid_argument otherwise). Both variances zero: p = 1 if the means
/// are equal, else p = 0.
TTestResult welch_t_test(const RunningStats& a, const RunningStats& b);

/// Standard normal CDF, Phi(x) = P(Z <= x); absolute error ~1e-16.
double normal_cdf(double x);

/// CDF of Student's t distribution with `dof` > 0 degrees of freedom (need not
/// be an integer), via the regularised incomplete beta function. Absolute
/// error ~1e-13; for t < 0 also relative accuracy ~1e-12 far into the tail
/// (the p-values of t_test / welch_t_test are computed the same way).
double student_t_cdf(double t, double dof);

/// Regularised incomplete beta function I_x(a, b) for a, b > 0, x in [0, 1]
/// (NaN outside); continued fraction (modified Lentz), relative accuracy
/// ~1e-13 for moderate a, b. I_x(a, b) = 1 - I_{1-x}(b, a).
double regularized_incomplete_beta(double a, double b, double x);

/// Sidak-corrected per-test threshold 1 - (1 - alpha)^(1/m): with m
/// independent tests each rejecting when p < threshold, the probability that
/// any rejects under the null hypotheses is exactly alpha.
/// alpha in (0, 1), m >= 1.
double sidak_threshold(double alpha, int test_count);

}  // namespace fsdiff
