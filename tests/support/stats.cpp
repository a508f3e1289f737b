#include "tests/support/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fsdiff {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Floor for the Lentz recurrences: keeps a vanishing denominator from
// producing 0 * inf.
constexpr double kTiny = 1e-300;
constexpr double kEps = 1e-15;
// The continued fraction needs O(sqrt(max(a, b))) terms; this bound allows
// a, b up to ~1e10 and only matters if something is badly wrong.
constexpr int kMaxIterations = 10'000'000;

// Continued fraction for I_x(a, b), converging fast for x < (a + 1) / (a + b + 2).
// y = 1 - x is passed separately so callers can supply it without cancellation.
double incomplete_beta_cf(double a, double b, double x, double y) {
    if (x == 0.0)
        return 0.0;
    if (y == 0.0)
        return 1.0;
    const double log_front = a * std::log(x) + b * std::log(y) -
                             (std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b)) - std::log(a);
    // I = front / (1 + d1 / (1 + d2 / (1 + ...))) with
    // d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1)), d_{2m} = m(b-m) x / ((a+2m-1)(a+2m)).
    // Modified Lentz for b_0 + a_1 / (b_1 + a_2 / (b_2 + ...)) with b_0 = 0
    // (hence f starts at kTiny), a_1 = 1, a_{j+1} = d_j, b_j = 1.
    double f = kTiny, c = kTiny, d = 0.0;
    for (int j = 0; j < kMaxIterations; ++j) {
        double num;
        if (j == 0) {
            num = 1.0;
        } else if (j % 2 == 1) {
            const double m = (j - 1) / 2;
            num = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
        } else {
            const double m = j / 2;
            num = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
        }
        d = 1.0 + num * d;
        if (std::abs(d) < kTiny)
            d = kTiny;
        d = 1.0 / d;
        c = 1.0 + num / c;
        if (std::abs(c) < kTiny)
            c = kTiny;
        const double delta = c * d;
        f *= delta;
        if (std::abs(delta - 1.0) < kEps)
            return std::exp(log_front) * f;
    }
    return kNaN;
}

// I_x(a, b) with y = 1 - x supplied exactly by the caller.
double incomplete_beta(double a, double b, double x, double y) {
    if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(y >= 0.0))
        return kNaN;
    if (x < (a + 1.0) / (a + b + 2.0))
        return incomplete_beta_cf(a, b, x, y);
    return 1.0 - incomplete_beta_cf(b, a, y, x);
}

// P(|T| >= |t|) for Student's t with dof degrees of freedom:
// I_{dof / (dof + t^2)}(dof / 2, 1 / 2).
double t_two_sided_p(double t, double dof) {
    if (std::isnan(t) || !(dof > 0.0))
        return kNaN;
    if (std::isinf(t))
        return 0.0;
    const double t2 = t * t;
    const double x = dof / (dof + t2), y = t2 / (dof + t2);
    return std::min(1.0, incomplete_beta(0.5 * dof, 0.5, x, y));
}

// Two-sided p-value when the standard error is 0: the statistic is either
// exactly 0 or infinite.
TTestResult degenerate(double difference, double dof) {
    TTestResult r;
    r.dof = dof;
    r.t = difference == 0.0 ? 0.0
                            : std::copysign(std::numeric_limits<double>::infinity(), difference);
    r.p_value = difference == 0.0 ? 1.0 : 0.0;
    return r;
}

}  // namespace

void RunningStats::add(double x) {
    if (n_ == 0)
        shift_ = x;
    ++n_;
    const double d = x - shift_;
    const double delta = d - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (d - mean_);
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
}

void RunningStats::merge(const RunningStats& other) {
    if (other.n_ == 0)
        return;
    if (n_ == 0) {
        *this = other;
        return;
    }
    const double na = static_cast<double>(n_), nb = static_cast<double>(other.n_);
    const double n = na + nb;
    // The other stream's mean relative to this one's shift.
    const double delta = (other.shift_ - shift_) + other.mean_ - mean_;
    mean_ += delta * (nb / n);
    m2_ += other.m2_ + delta * delta * (na * nb / n);
    n_ += other.n_;
    min_ = std::min(min_, other.min_);
    max_ = std::max(max_, other.max_);
}

double RunningStats::variance() const {
    return n_ < 2 ? 0.0 : std::max(0.0, m2_) / static_cast<double>(n_ - 1);
}

double RunningStats::std_dev() const {
    return std::sqrt(variance());
}

double RunningStats::std_error() const {
    return n_ < 2 ? 0.0 : std::sqrt(variance() / static_cast<double>(n_));
}

TTestResult t_test(const RunningStats& s, double mu) {
    if (s.count() < 2) {
        throw std::invalid_argument("t_test: need at least 2 values, got " +
                                    std::to_string(s.count()));
    }
    const double dof = static_cast<double>(s.count() - 1);
    const double se = s.std_error();
    if (se == 0.0)
        return degenerate(s.mean() - mu, dof);
    TTestResult r;
    r.dof = dof;
    r.t = (s.mean() - mu) / se;
    r.p_value = t_two_sided_p(r.t, r.dof);
    return r;
}

TTestResult welch_t_test(const RunningStats& a, const RunningStats& b) {
    if (a.count() < 2 || b.count() < 2) {
        throw std::invalid_argument("welch_t_test: need at least 2 values in each sample, got " +
                                    std::to_string(a.count()) + " and " +
                                    std::to_string(b.count()));
    }
    const double va = a.variance() / static_cast<double>(a.count());
    const double vb = b.variance() / static_cast<double>(b.count());
    const double se2 = va + vb;
    if (se2 == 0.0) {
        return degenerate(a.mean() - b.mean(), static_cast<double>(a.count() + b.count() - 2));
    }
    TTestResult r;
    // Welch-Satterthwaite: the dof of a chi-square matching the first two
    // moments of va + vb.
    r.dof = se2 * se2 /
            (va * va / static_cast<double>(a.count() - 1) +
             vb * vb / static_cast<double>(b.count() - 1));
    r.t = (a.mean() - b.mean()) / std::sqrt(se2);
    r.p_value = t_two_sided_p(r.t, r.dof);
    return r;
}

double normal_cdf(double x) {
    return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

double student_t_cdf(double t, double dof) {
    if (std::isnan(t) || !(dof > 0.0))
        return kNaN;
    if (std::isinf(t))
        return t > 0.0 ? 1.0 : 0.0;
    // The tail beyond |t| is half the two-sided p-value; computing the tail
    // directly keeps relative accuracy for very negative and very positive t.
    const double tail = 0.5 * t_two_sided_p(t, dof);
    return t < 0.0 ? tail : 1.0 - tail;
}

double regularized_incomplete_beta(double a, double b, double x) {
    if (!(x >= 0.0 && x <= 1.0))
        return kNaN;
    return incomplete_beta(a, b, x, 1.0 - x);
}

double sidak_threshold(double alpha, int test_count) {
    if (!(alpha > 0.0 && alpha < 1.0) || test_count < 1)
        return kNaN;
    // 1 - (1 - alpha)^(1/m) without cancellation for small alpha / large m.
    return -std::expm1(std::log1p(-alpha) / static_cast<double>(test_count));
}

}  // namespace fsdiff
