// Statistical tests of the lobe's sampler (src/diffraction/lobe.h):
// - chi-square goodness of fit of sample() against pdf() on the xi plane;
// - the weighted samples reproduce g_xi: per region, the mean of
//   weight * [xi in region] equals the quadrature of g over it;
// - lobe sampling and uniform sampling of the disk estimate the same int g.
// All checks of this file form one family at level 0.01 (Sidak-corrected).
// FSDIFF_STAT_VERBOSE=1 prints every statistic.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/rng.h"
#include "tests/support/chi2.h"
#include "tests/support/lobe_configurations.h"
#include "tests/support/plane_quadrature.h"
#include "tests/support/stats.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kFamilyAlpha = 0.01;
constexpr int kConfigurations = 4;
constexpr int kRegions = 6 * 8;  // coarse polar regions of the weighted-histogram test
// Per configuration: 1 chi-square, kRegions region t-tests, 1 two-estimator test.
constexpr int kTestCount = kConfigurations * (2 + kRegions);
constexpr int kSamples = 400000;

bool verbose() {
    const char* v = std::getenv("FSDIFF_STAT_VERBOSE");
    return v != nullptr && v[0] != '\0' && v[0] != '0';
}

double lobe_scale(const Lobe& lobe) {
    double l = 0;
    for (const EdgePiece& e : lobe.aperture().edges)
        l = std::max(l, lobe.aperture().k * std::max(e.mask_length, glm::length(e.e)));
    return 1.0 / l;  // the narrowest canonical unit in xi
}

// Index of the polar cell of xi on (radii, n_theta), or -1 beyond the last radius.
int cell_of(const glm::dvec2& xi, const std::vector<double>& radii, int n_theta) {
    const double r = glm::length(xi);
    if (!(r < radii.back()))
        return -1;
    const int i =
        static_cast<int>(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin()) - 1;
    double t = std::atan2(xi.y, xi.x);
    if (t < 0)
        t += 2 * kPiD;
    const int j = std::min(static_cast<int>(t / (2 * kPiD) * n_theta), n_theta - 1);
    return i * n_theta + j;
}

}  // namespace

TEST_CASE("lobe sampling: chi-square of sample() against pdf() on the xi plane", "[stat]") {
    const double threshold = sidak_threshold(kFamilyAlpha, kTestCount);
    for (const auto& [name, lobe] : test::lobe_configurations()) {
        INFO(name);
        REQUIRE_FALSE(lobe.empty());
        // Polar cells out to r = 3 (warped radially), plus one cell beyond.
        const int n_r = 40, n_theta = 36;
        const std::vector<double> radii = test::warped_radii(3.0, 0.3 * lobe_scale(lobe), n_r);
        std::vector<double> expected(n_r * n_theta + 1, 0.0);
        double inside = 0;
        for (int i = 0; i < n_r; ++i)
            for (int j = 0; j < n_theta; ++j) {
                const double p = test::integrate_polar_cell(
                    [&](const glm::dvec2& xi) { return lobe.pdf(xi); }, radii[i], radii[i + 1],
                    2 * kPiD * j / n_theta, 2 * kPiD * (j + 1) / n_theta, 1e-9, 3);
                expected[i * n_theta + j] = kSamples * p;
                inside += p;
            }
        // pdf() integrates to 1 (tests/unit/lobe_test.cpp), so the rest is beyond.
        expected.back() = kSamples * std::max(0.0, 1.0 - inside);
        std::vector<double> observed(expected.size(), 0.0);
        Rng rng(11, 2);
        for (int n = 0; n < kSamples; ++n) {
            const LobeSample s =
                lobe.sample(rng.uniform_double(), {rng.uniform_double(), rng.uniform_double()});
            const int c = cell_of(s.xi, radii, n_theta);
            observed[c < 0 ? expected.size() - 1 : static_cast<std::size_t>(c)] += 1;
        }
        // Pool cells expecting fewer than 5.
        double chi2 = 0, pool_e = 0, pool_o = 0;
        int cells = 0;
        for (std::size_t c = 0; c < expected.size(); ++c) {
            if (expected[c] < 5) {
                pool_e += expected[c];
                pool_o += observed[c];
                continue;
            }
            chi2 += (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c];
            ++cells;
        }
        if (pool_e > 0) {
            CHECK((pool_e >= 5 || pool_o < 20));  // a pooled cell with mass where none is expected
            if (pool_e >= 5) {
                chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
                ++cells;
            }
        }
        const double p_value = regularized_gamma_q(0.5 * (cells - 1), 0.5 * chi2);
        if (verbose())
            std::printf("chi2 %-28s cells %4d chi2 %9.1f p %.4f (pdf mass on r<3: %.6f)\n", name,
                        cells, chi2, p_value, inside);
        INFO("chi2 = " << chi2 << " over " << cells << " cells, p = " << p_value);
        CHECK(p_value >= threshold);
    }
}

TEST_CASE("lobe sampling: weighted samples reproduce g, and agree with uniform sampling",
          "[stat]") {
    const double threshold = sidak_threshold(kFamilyAlpha, kTestCount);
    for (const auto& [name, lobe] : test::lobe_configurations()) {
        INFO(name);
        // Coarse polar regions of the propagating disk.
        const int n_r = 6, n_theta = 8;
        const std::vector<double> radii = test::warped_radii(1.0, lobe_scale(lobe), n_r);
        std::vector<double> integral(n_r * n_theta);
        double total = 0;
        for (int i = 0; i < n_r; ++i)
            for (int j = 0; j < n_theta; ++j) {
                // Subcells, each adaptive: the lobe oscillates within a region.
                const int sub_r = 12, sub_t = 8;
                double sum = 0;
                for (int a = 0; a < sub_r; ++a)
                    for (int b = 0; b < sub_t; ++b) {
                        const double r0 = radii[i] + (radii[i + 1] - radii[i]) * a / sub_r;
                        const double r1 = radii[i] + (radii[i + 1] - radii[i]) * (a + 1) / sub_r;
                        const double t0 = 2 * kPiD * (j + double(b) / sub_t) / n_theta;
                        const double t1 = 2 * kPiD * (j + double(b + 1) / sub_t) / n_theta;
                        sum += test::integrate_polar_cell(
                            [&](const glm::dvec2& xi) { return lobe.eval(xi); }, r0, r1, t0, t1,
                            1e-10, 4);
                    }
                integral[i * n_theta + j] = sum;
                total += sum;
            }
        std::vector<RunningStats> region(n_r * n_theta);
        RunningStats all, uniform;
        Rng rng(5, 9);
        for (int n = 0; n < kSamples; ++n) {
            const LobeSample s =
                lobe.sample(rng.uniform_double(), {rng.uniform_double(), rng.uniform_double()});
            const int c = cell_of(s.xi, radii, n_theta);
            for (int r = 0; r < n_r * n_theta; ++r)
                region[r].add(r == c ? s.weight : 0.0);
            all.add(s.weight);
            // Uniform on the unit disk: int g = pi E[g].
            const double rr = std::sqrt(rng.uniform_double()), t = 2 * kPiD * rng.uniform_double();
            uniform.add(kPiD * lobe.eval({rr * std::cos(t), rr * std::sin(t)}));
        }
        int worst = -1;
        double worst_p = 1;
        for (int r = 0; r < n_r * n_theta; ++r) {
            const TTestResult t = t_test(region[r], integral[r]);
            if (t.p_value < worst_p) {
                worst_p = t.p_value;
                worst = r;
            }
        }
        const TTestResult two = welch_t_test(all, uniform);
        if (verbose())
            std::printf(
                "g   %-28s int g %.6f, IS mean %.6f +- %.6f, uniform %.6f +- %.6f, "
                "worst region %d p %.4f, IS vs uniform p %.4f\n",
                name, total, all.mean(), all.std_error(), uniform.mean(), uniform.std_error(),
                worst, worst_p, two.p_value);
        INFO("int g = " << total << ", IS mean weight " << all.mean() << " +- " << all.std_error()
                        << ", uniform " << uniform.mean() << " +- " << uniform.std_error()
                        << "; worst region " << worst << " p = " << worst_p);
        CHECK(worst_p >= threshold);
        CHECK(two.p_value >= threshold);
        // The regions tile the disk: their quadratures add up to the whole.
        CHECK(std::abs(all.mean() - total) < 6 * all.std_error());
    }
}
