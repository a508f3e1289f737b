#include "tests/support/gauss_legendre.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fsdiff::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxOrder = 64;

// Legendre P_n and its derivative at x, by the three-term recurrence.
void legendre(int n, double x, double& p, double& dp) {
    double p0 = 1.0;
    double p1 = x;
    for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
    }
    p = n == 0 ? 1.0 : p1;
    dp = n * (x * p1 - p0) / (x * x - 1.0);
}

GaussRule make_gauss_rule(int n) {
    GaussRule rule;
    rule.x.resize(static_cast<std::size_t>(n));
    rule.w.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        // Tricomi's initial guess, then Newton; the roots are simple.
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
        double p = 0.0;
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            legendre(n, x, p, dp);
            const double dx = p / dp;
            x -= dx;
            if (std::fabs(dx) <= 2.0 * kEps) {
                break;
            }
        }
        legendre(n, x, p, dp);
        const auto idx = static_cast<std::size_t>(i);
        rule.x[idx] = 0.5 * (1.0 - x);                          // ascending on [0, 1]
        rule.w[idx] = 1.0 / ((1.0 - x) * (1.0 + x) * dp * dp);  // 2 / (...) halved for [0, 1]
    }
    return rule;
}

}  // namespace

const GaussRule& gauss_rule(int n) {
    static const std::vector<GaussRule> rules = [] {
        std::vector<GaussRule> r(kMaxOrder + 1);
        for (int order = 1; order <= kMaxOrder; ++order) {
            r[static_cast<std::size_t>(order)] = make_gauss_rule(order);
        }
        return r;
    }();
    if (n < 1 || n > kMaxOrder)
        throw std::invalid_argument("gauss_rule: order outside 1..64");
    return rules[static_cast<std::size_t>(n)];
}

}  // namespace fsdiff::test
