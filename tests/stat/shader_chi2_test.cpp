// Chi-square tests of every non-delta shader's sample() against its pdf():
// the sampled directions must have exactly the density pdf() reports, and
// the sampler must reject (return nullopt) exactly the missing mass.
//
// All configurations in this file form one family of tests at level 0.01
// (Sidak-corrected). Set FSDIFF_STAT_VERBOSE=1 to print every p-value.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/rng.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"
#include "tests/support/chi2.h"

using namespace fsdiff;

namespace {

constexpr double kFamilyAlpha = 0.01;
// 5 incident directions x (lambert + 4 conductors + mix).
constexpr int kTestCount = 5 * 6;
constexpr int kSamples = 1000000;
// 10k x 20k bins with k = 8: ~78 samples per cell on average; even, so the
// horizon, where the conductor pdf jumps to 0, is a cell edge.
constexpr int kThetaBins = 80, kPhiBins = 160;

// theta_o in degrees; 120 is the back side (wo.z < 0). phi_o is off the axes
// so that no symmetry of the cell grid hides an error.
const double kThetaO[] = {0.0, 30.0, 60.0, 85.0, 120.0};

vec3 incident(double theta_deg) {
    const double t = theta_deg * 3.14159265358979323846 / 180.0, phi = 0.7;
    return vec3(static_cast<float>(std::sin(t) * std::cos(phi)),
                static_cast<float>(std::sin(t) * std::sin(phi)), static_cast<float>(std::cos(t)));
}

bool verbose() {
    const char* v = std::getenv("FSDIFF_STAT_VERBOSE");
    return v != nullptr && v[0] != '\0' && v[0] != '0';
}

void run(const std::string& label, const std::function<std::unique_ptr<Bsdf>()>& make,
         std::uint64_t seed) {
    const std::unique_ptr<Bsdf> bsdf = make();
    for (double theta : kThetaO) {
        const vec3 wo = incident(theta);
        // A delta sample from a non-delta shader is a bug the chi-square
        // statistic would not see (its direction may well have pdf > 0).
        int delta_samples = 0;
        const Chi2Result r = chi2_test_sphere(
            [&](Rng& rng) -> std::optional<vec3> {
                const vec2 u(rng.uniform(), rng.uniform());
                const auto s = bsdf->sample(wo, u, rng.uniform());
                if (!s)
                    return std::nullopt;
                delta_samples += s->delta;
                return s->wi;
            },
            [&](const vec3& wi) { return static_cast<double>(bsdf->pdf(wo, wi)); }, kSamples,
            kThetaBins, kPhiBins, kFamilyAlpha, kTestCount, seed++);
        if (verbose()) {
            std::printf(
                "chi2 %-22s theta_o %5.1f: p = %.4g (chi2 %.1f, dof %d), integral %.6f, "
                "rejected %d\n",
                label.c_str(), theta, r.p_value, r.chi2, r.dof, r.pdf_integral, r.rejected_samples);
        }
        INFO(label << ", theta_o = " << theta << " deg: " << r.reason);
        CHECK(r.passed);
        CHECK(delta_samples == 0);
    }
}

}  // namespace

TEST_CASE("lambert sampling matches its pdf", "[stat]") {
    run(
        "lambert", [] { return make_lambert(Spectrum(0.7f)); }, 100);
}

TEST_CASE("conductor (GGX visible normals) sampling matches its pdf", "[stat]") {
    std::uint64_t seed = 200;
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        run(
            "conductor alpha " + std::to_string(alpha).substr(0, 4),
            [alpha] { return make_conductor(Spectrum(0.9f, 0.6f, 0.3f), alpha); }, seed);
        seed += 100;
    }
}

TEST_CASE("mix sampling matches its pdf", "[stat]") {
    run(
        "mix(lambert, cond 0.3)",
        [] {
            return make_mix(make_lambert(Spectrum(0.7f)),
                            make_conductor(Spectrum(0.9f, 0.6f, 0.3f), 0.3f), 0.4f);
        },
        700);
}
