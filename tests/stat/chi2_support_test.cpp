// Tests of the statistical harness itself (tests/support/chi2.h, stats.h):
// it must accept correct samplers, reject wrong ones, report broken inputs,
// and its special functions must match independent closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/math.h"
#include "core/rng.h"
#include "core/warp.h"
#include "tests/support/chi2.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

vec2 next2(Rng& rng) {
    return vec2(rng.uniform(), rng.uniform());
}

double cosine_pdf(const vec3& w) {
    return w.z > 0.0f ? static_cast<double>(w.z) / kPiD : 0.0;
}

std::optional<vec3> cosine_sampler(Rng& rng) {
    const vec3 w = square_to_cosine_hemisphere(next2(rng));
    // Points rounded onto the disk's rim have pdf 0: reject them like a shader must.
    if (!(w.z > 0.0f))
        return std::nullopt;
    return w;
}

// Smallest lo and largest hi with P(X < lo) <= tail and P(X > hi) <= tail for
// X ~ Binomial(n, p), from the exact pmf (independent of the code under test).
std::pair<int, int> binomial_band(int n, double p, double tail) {
    std::vector<double> pmf(static_cast<size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) {
        pmf[static_cast<size_t>(k)] =
            std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                     k * std::log(p) + (n - k) * std::log1p(-p));
    }
    int lo = 0;
    double below = 0.0;
    while (below + pmf[static_cast<size_t>(lo)] <= tail)
        below += pmf[static_cast<size_t>(lo++)];
    int hi = n;
    double above = 0.0;
    while (above + pmf[static_cast<size_t>(hi)] <= tail)
        above += pmf[static_cast<size_t>(hi--)];
    return {lo, hi};
}

double standard_normal(Rng& rng) {
    // Box-Muller; 1 - u is in (0, 1], so the log is finite.
    const double u1 = 1.0 - rng.uniform_double(), u2 = rng.uniform_double();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPiD * u2);
}

// Student t density, for an independent check of student_t_cdf by quadrature.
double t_density(double t, double nu) {
    return std::exp(std::lgamma(0.5 * (nu + 1.0)) - std::lgamma(0.5 * nu) -
                    0.5 * std::log(nu * kPiD) - 0.5 * (nu + 1.0) * std::log1p(t * t / nu));
}

double simpson(double (*f)(double, double), double param, double a, double b, int intervals) {
    const double h = (b - a) / intervals;
    double sum = f(a, param) + f(b, param);
    for (int i = 1; i < intervals; ++i)
        sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h, param);
    return sum * h / 3.0;
}

}  // namespace

// Integrals of pdfs are checked to 1e-6, the relative accuracy integrate_sphere
// documents (the integrand sees float directions, so ~1e-8 is the floor).

TEST_CASE("chi2 harness accepts correct samplers", "[stat]") {
    // Three independent tests in this case.
    constexpr int kTests = 3;
    SECTION("cosine hemisphere") {
        const Chi2Result r =
            chi2_test_sphere(cosine_sampler, cosine_pdf, 500000, 32, 64, 0.01, kTests, 1);
        INFO(r.reason);
        CHECK(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(1e-6));
        CHECK(r.dof > 100);
    }
    SECTION("uniform sphere") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> { return square_to_uniform_sphere(next2(rng)); },
            [](const vec3&) { return 1.0 / (4.0 * kPiD); }, 500000, 32, 64, 0.01, kTests, 2);
        INFO(r.reason);
        CHECK(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(1e-12));
    }
    SECTION("sampler that rejects half of its samples, with a pdf integrating to 1/2") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                const vec3 w = square_to_uniform_sphere(next2(rng));
                if (!(w.z > 0.0f))
                    return std::nullopt;
                return w;
            },
            [](const vec3& w) { return w.z > 0.0f ? 1.0 / (4.0 * kPiD) : 0.0; }, 500000, 32, 64,
            0.01, kTests, 3);
        INFO(r.reason);
        CHECK(r.passed);
        CHECK(r.pdf_integral == Approx(0.5).epsilon(1e-6));
        CHECK(r.rejected_samples == Approx(250000).margin(5 * std::sqrt(125000.0)));
    }
}

TEST_CASE("chi2 harness rejects samplers that do not match their pdf", "[stat]") {
    constexpr int kTests = 3;
    SECTION("uniform hemisphere samples against the cosine pdf") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                vec3 w = square_to_uniform_sphere(next2(rng));
                w.z = std::abs(w.z);
                if (!(w.z > 0.0f))
                    return std::nullopt;
                return w;
            },
            cosine_pdf, 200000, 32, 64, 0.01, kTests, 4);
        CHECK_FALSE(r.passed);
        CHECK(r.p_value < r.threshold);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(1e-6));
        CHECK(r.reason.find("chi2") != std::string::npos);
    }
    SECTION("cosine samples whose azimuth misses a 2% wedge") {
        // Subtle: the pdf still integrates to 1 and the marginal in theta is exact.
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                const std::optional<vec3> w = cosine_sampler(rng);
                if (!w)
                    return w;
                const float phi = std::atan2(w->y, w->x) * 0.98f;
                const float s = std::sqrt(w->x * w->x + w->y * w->y);
                return vec3(s * std::cos(phi), s * std::sin(phi), w->z);
            },
            cosine_pdf, 500000, 32, 64, 0.01, kTests, 5);
        CHECK_FALSE(r.passed);
        CHECK(r.p_value < r.threshold);
    }
    SECTION("sampler that rejects more often than its pdf says") {
        // Drops the 5% of uniform-sphere samples with 0 < z < 0.1 beyond the
        // lower hemisphere, while the pdf claims all of z > 0.
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                const vec3 w = square_to_uniform_sphere(next2(rng));
                if (!(w.z > 0.1f))
                    return std::nullopt;
                return w;
            },
            [](const vec3& w) { return w.z > 0.0f ? 1.0 / (4.0 * kPiD) : 0.0; }, 200000, 32, 64,
            0.01, kTests, 6);
        CHECK_FALSE(r.passed);
        CHECK(r.p_value < r.threshold);
    }
}

TEST_CASE("chi2 harness reports broken samplers and pdfs", "[stat]") {
    SECTION("pdf integrating to more than 1") {
        const Chi2Result r = chi2_test_sphere(
            cosine_sampler, [](const vec3& w) { return 1.5 * cosine_pdf(w); }, 1000, 16, 32, 0.01,
            1, 7);
        CHECK_FALSE(r.passed);
        CHECK(r.pdf_integral == Approx(1.5).epsilon(1e-6));
        CHECK(r.reason.find("integrates") != std::string::npos);
    }
    SECTION("NaN sample") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                const std::optional<vec3> w = cosine_sampler(rng);
                if (w && w->z > 0.999f)
                    return vec3(std::numeric_limits<float>::quiet_NaN());
                return w;
            },
            cosine_pdf, 100000, 16, 32, 0.01, 1, 8);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("not finite") != std::string::npos);
    }
    SECTION("sample outside the domain (not unit length)") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> {
                const std::optional<vec3> w = cosine_sampler(rng);
                if (!w)
                    return w;
                return *w * 1.01f;
            },
            cosine_pdf, 1000, 16, 32, 0.01, 1, 9);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("not a direction") != std::string::npos);
    }
    SECTION("sample where pdf() == 0") {
        const Chi2Result r = chi2_test_sphere(
            [](Rng& rng) -> std::optional<vec3> { return square_to_uniform_sphere(next2(rng)); },
            cosine_pdf, 1000, 16, 32, 0.01, 1, 10);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("pdf() = 0") != std::string::npos);
    }
    SECTION("pdf that returns NaN somewhere") {
        const Chi2Result r = chi2_test_sphere(
            cosine_sampler,
            [](const vec3& w) {
                return w.z > 0.99f ? std::numeric_limits<double>::quiet_NaN() : cosine_pdf(w);
            },
            1000, 16, 32, 0.01, 1, 11);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("pdf() returned") != std::string::npos);
    }
    SECTION("odd theta_bins: the horizon would not be a cell edge") {
        const Chi2Result r =
            chi2_test_sphere(cosine_sampler, cosine_pdf, 1000, 15, 32, 0.01, 1, 12);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("invalid") != std::string::npos);
    }
    SECTION("too few samples for any cell to expect 5") {
        const Chi2Result r = chi2_test_sphere(cosine_sampler, cosine_pdf, 20, 16, 32, 0.01, 1, 13);
        CHECK_FALSE(r.passed);
        CHECK(r.reason.find("fewer than 2 cells") != std::string::npos);
    }
}

TEST_CASE("chi2 p-values are uniform for a correct sampler", "[stat]") {
    // If the statistic, the pooling or the degrees of freedom were off, the
    // p-values of a correct sampler would pile up near 0 or near 1.
    constexpr int kRuns = 200;
    int below_01 = 0, below_05 = 0;
    for (int run = 0; run < kRuns; ++run) {
        const Chi2Result r = chi2_test_sphere(cosine_sampler, cosine_pdf, 20000, 8, 16, 0.01, 1,
                                              1000 + static_cast<std::uint64_t>(run));
        REQUIRE(std::isfinite(r.p_value));
        below_01 += r.p_value < 0.1;
        below_05 += r.p_value < 0.5;
    }
    const auto band_01 = binomial_band(kRuns, 0.1, 1e-4);
    const auto band_05 = binomial_band(kRuns, 0.5, 1e-4);
    INFO("p < 0.1: " << below_01 << ", p < 0.5: " << below_05);
    CHECK(below_01 >= band_01.first);
    CHECK(below_01 <= band_01.second);
    CHECK(below_05 >= band_05.first);
    CHECK(below_05 <= band_05.second);
}

TEST_CASE("integrate_sphere against closed forms", "[stat]") {
    CHECK(integrate_sphere([](const vec3&) { return 1.0; }, 8, 16) ==
          Approx(4.0 * kPiD).epsilon(1e-12));
    CHECK(integrate_sphere([](const vec3& w) { return std::max(0.0, static_cast<double>(w.z)); }, 8,
                           16) == Approx(kPiD).epsilon(1e-6));
    // A narrow von Mises-Fisher lobe (angular width ~1/sqrt(kappa) = 0.03 rad)
    // off the axes: only an adaptive rule gets it right with these cells.
    const double kappa = 1000.0;
    const dvec3 mu = glm::normalize(dvec3(0.3, -0.5, 0.6));
    const auto vmf = [&](const vec3& w) {
        return kappa / (2.0 * kPiD * -std::expm1(-2.0 * kappa)) *
               std::exp(kappa * (glm::dot(mu, dvec3(w)) - 1.0));
    };
    CHECK(integrate_sphere(vmf, 32, 64) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("incomplete gamma and the chi-square CDF match closed forms", "[stat]") {
    for (double x : {1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0, 60.0}) {
        INFO("x = " << x);
        CHECK(chi2_cdf(x, 2.0) == Approx(-std::expm1(-0.5 * x)).epsilon(1e-13));
        CHECK(regularized_gamma_p(1.0, x) == Approx(-std::expm1(-x)).epsilon(1e-13));
        CHECK(regularized_gamma_q(1.0, x) == Approx(std::exp(-x)).epsilon(1e-12));
        CHECK(regularized_gamma_p(0.5, x) == Approx(std::erf(std::sqrt(x))).epsilon(1e-13));
        CHECK(regularized_gamma_q(0.5, x) == Approx(std::erfc(std::sqrt(x))).epsilon(1e-11));
    }
    // Integer a: Q(a, x) = P(Poisson(x) < a) = sum_{j<a} e^-x x^j / j!. Covers
    // both the series (x < a + 1) and the continued fraction, and the large-a
    // regime of chi-square tests with many cells.
    for (int a : {3, 50, 500, 4000}) {
        for (double f : {0.7, 0.95, 1.0, 1.05, 1.3}) {
            const double x = f * a;
            // Both tails summed directly, so neither is a difference of near-equal numbers.
            const auto poisson = [x](int j) {
                return std::exp(-x + j * std::log(x) - std::lgamma(j + 1.0));
            };
            double q = 0.0, p = 0.0;
            for (int j = 0; j < a; ++j)
                q += poisson(j);
            for (int j = a; j < 4 * a + 100; ++j)
                p += poisson(j);
            INFO("a = " << a << ", x = " << x);
            CHECK(regularized_gamma_q(a, x) == Approx(q).epsilon(1e-10));
            CHECK(regularized_gamma_p(a, x) == Approx(p).epsilon(1e-10));
        }
    }
    // Far upper tail, where 1 - P would have lost all digits.
    CHECK(regularized_gamma_q(3.0, 50.0) ==
          Approx(std::exp(-50.0) * (1.0 + 50.0 + 1250.0)).epsilon(1e-11));
    CHECK(std::isnan(regularized_gamma_p(-1.0, 1.0)));
    CHECK(std::isnan(regularized_gamma_p(1.0, -1.0)));
}

TEST_CASE("incomplete beta and the t CDF match closed forms", "[stat]") {
    for (double t : {-30.0, -3.0, -1.0, -0.2, 0.0, 0.5, 2.0, 10.0}) {
        INFO("t = " << t);
        CHECK(student_t_cdf(t, 1.0) == Approx(0.5 + std::atan(t) / kPiD).epsilon(1e-12));
        CHECK(student_t_cdf(t, 2.0) ==
              Approx(0.5 + t / (2.0 * std::sqrt(2.0 + t * t))).epsilon(1e-12));
    }
    // Non-integer dof (Welch) against quadrature of the density.
    for (double nu : {3.0, 7.3, 41.5}) {
        for (double t : {0.4, 1.7, 3.2}) {
            INFO("nu = " << nu << ", t = " << t);
            const double expected = 0.5 + simpson(t_density, nu, 0.0, t, 2000);
            CHECK(student_t_cdf(t, nu) == Approx(expected).epsilon(1e-11));
            CHECK(student_t_cdf(-t, nu) == Approx(1.0 - expected).epsilon(1e-10));
        }
    }
    // Large dof tends to the normal; the difference is O(1/dof).
    CHECK(std::abs(student_t_cdf(1.5, 1e6) - normal_cdf(1.5)) < 1e-6);
    CHECK(std::abs(student_t_cdf(-2.5, 1e8) - normal_cdf(-2.5)) < 1e-8);
    for (double x : {0.01, 0.3, 0.75, 0.99}) {
        INFO("x = " << x);
        CHECK(regularized_incomplete_beta(2.5, 1.0, x) == Approx(std::pow(x, 2.5)).epsilon(1e-13));
        CHECK(regularized_incomplete_beta(1.0, 3.5, x) ==
              Approx(-std::expm1(3.5 * std::log1p(-x))).epsilon(1e-12));
        CHECK(regularized_incomplete_beta(4.2, 0.7, x) +
                  regularized_incomplete_beta(0.7, 4.2, 1.0 - x) ==
              Approx(1.0).epsilon(1e-14));
    }
    // I_p(k, n - k + 1) = P(Binomial(n, p) >= k).
    const int n = 50;
    const double p = 0.3;
    for (int k = 5; k <= 25; k += 5) {
        double tail = 0.0;
        for (int j = k; j <= n; ++j) {
            tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) -
                             std::lgamma(n - j + 1.0) + j * std::log(p) + (n - j) * std::log1p(-p));
        }
        INFO("k = " << k);
        CHECK(regularized_incomplete_beta(k, n - k + 1, p) == Approx(tail).epsilon(1e-11));
    }
    CHECK(regularized_incomplete_beta(2.0, 3.0, 0.0) == 0.0);
    CHECK(regularized_incomplete_beta(2.0, 3.0, 1.0) == 1.0);
    CHECK(std::isnan(regularized_incomplete_beta(2.0, 3.0, 1.5)));
}

TEST_CASE("normal CDF and Sidak threshold", "[stat]") {
    CHECK(normal_cdf(0.0) == 0.5);
    CHECK(normal_cdf(1.959963984540054) == Approx(0.975).epsilon(1e-14));
    CHECK(normal_cdf(-1.0) == Approx(0.15865525393145705).epsilon(1e-14));
    CHECK(normal_cdf(-8.0) == Approx(6.22096057427178e-16).epsilon(1e-10));
    CHECK(sidak_threshold(0.01, 1) == Approx(0.01).epsilon(1e-14));
    CHECK(sidak_threshold(0.05, 10) == Approx(1.0 - std::pow(0.95, 0.1)).epsilon(1e-12));
    CHECK(std::isnan(sidak_threshold(0.0, 10)));
}

TEST_CASE("RunningStats matches a two-pass computation", "[stat]") {
    // A large offset defeats the naive sum-of-squares formula; Welford must not care.
    Rng rng(42, 0);
    std::vector<double> xs;
    for (int i = 0; i < 10000; ++i)
        xs.push_back(1e9 + standard_normal(rng));
    RunningStats all, first, second;
    for (size_t i = 0; i < xs.size(); ++i) {
        all.add(xs[i]);
        (i < 3000 ? first : second).add(xs[i]);
    }
    // Reference from the exact differences x - 1e9 (Sterbenz), two passes.
    double mean_d = 0.0;
    for (double x : xs)
        mean_d += x - 1e9;
    mean_d /= static_cast<double>(xs.size());
    double m2 = 0.0;
    for (double x : xs)
        m2 += (x - 1e9 - mean_d) * (x - 1e9 - mean_d);
    const double mean = 1e9 + mean_d;
    const double var = m2 / static_cast<double>(xs.size() - 1);
    CHECK(all.count() == 10000);
    CHECK(all.mean() == Approx(mean).epsilon(1e-15));
    CHECK(all.variance() == Approx(var).epsilon(1e-12));
    CHECK(all.std_error() == Approx(std::sqrt(var / 10000.0)).epsilon(1e-12));
    first.merge(second);
    CHECK(first.count() == all.count());
    CHECK(first.mean() == Approx(all.mean()).epsilon(1e-15));
    CHECK(first.variance() == Approx(all.variance()).epsilon(1e-12));
    CHECK(first.min() == all.min());
    CHECK(first.max() == all.max());
    RunningStats empty;
    CHECK(empty.variance() == 0.0);
    empty.merge(all);
    CHECK(empty.mean() == all.mean());
}

TEST_CASE("t-tests: uniform p-values under the null, tiny ones under a shift", "[stat]") {
    constexpr int kRuns = 200;
    const auto band = binomial_band(kRuns, 0.05, 1e-4);
    Rng rng(7, 3);
    SECTION("one-sample") {
        int rejections = 0;
        for (int run = 0; run < kRuns; ++run) {
            RunningStats s;
            for (int i = 0; i < 20; ++i)
                s.add(3.0 + 2.0 * standard_normal(rng));
            rejections += t_test(s, 3.0).p_value < 0.05;
        }
        INFO("rejections: " << rejections << " of " << kRuns);
        CHECK(rejections >= band.first);
        CHECK(rejections <= band.second);

        RunningStats shifted;
        for (int i = 0; i < 100; ++i)
            shifted.add(1.0 + standard_normal(rng));
        const TTestResult r = t_test(shifted, 0.0);
        CHECK(r.t > 0.0);
        CHECK(r.dof == 99.0);
        CHECK(r.p_value < 1e-8);
    }
    SECTION("Welch, unequal variances and sizes") {
        int rejections = 0;
        for (int run = 0; run < kRuns; ++run) {
            RunningStats a, b;
            for (int i = 0; i < 15; ++i)
                a.add(standard_normal(rng));
            for (int i = 0; i < 40; ++i)
                b.add(3.0 * standard_normal(rng));
            rejections += welch_t_test(a, b).p_value < 0.05;
        }
        INFO("rejections: " << rejections << " of " << kRuns);
        CHECK(rejections >= band.first);
        CHECK(rejections <= band.second);

        RunningStats a, b;
        for (int i = 0; i < 100; ++i)
            a.add(standard_normal(rng));
        for (int i = 0; i < 100; ++i)
            b.add(1.5 + 2.0 * standard_normal(rng));
        const TTestResult r = welch_t_test(a, b);
        CHECK(r.t < 0.0);
        CHECK(r.p_value < 1e-8);
    }
    SECTION("p-value of a known statistic") {
        // Two values with mean 1 and sample sd sqrt(2): t = 1 / (sqrt(2) / sqrt(2)) = 1, dof 1,
        // p = 2 (1 - (1/2 + atan(1) / pi)) = 1/2.
        RunningStats s;
        s.add(0.0);
        s.add(2.0);
        const TTestResult r = t_test(s, 0.0);
        CHECK(r.t == Approx(1.0).epsilon(1e-14));
        CHECK(r.p_value == Approx(0.5).epsilon(1e-12));
    }
    SECTION("degenerate inputs") {
        RunningStats constant;
        for (int i = 0; i < 5; ++i)
            constant.add(2.0);
        CHECK(t_test(constant, 2.0).p_value == 1.0);
        CHECK(t_test(constant, 2.5).p_value == 0.0);
        RunningStats one;
        one.add(1.0);
        CHECK_THROWS_AS(t_test(one, 0.0), std::invalid_argument);
        CHECK_THROWS_AS(welch_t_test(one, constant), std::invalid_argument);
    }
}
