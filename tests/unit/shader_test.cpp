// Fast deterministic checks of the shaders against the contract in
// shaders/bsdf.h. Statistical tests of sample() vs pdf() are in
// tests/stat/shader_chi2_test.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/rng.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"
#include "tests/support/chi2.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

constexpr double kDeg = kPiD / 180.0;

double sq(double x) {
    return x * x;
}

// Quadrature grid for integrals over the sphere: even, so the horizon is a
// cell edge, and fine enough for the narrowest lobe tested (alpha = 0.05).
constexpr int kThetaBins = 32, kPhiBins = 64;

vec3 spherical(double theta_deg, double phi) {
    const double t = theta_deg * kDeg;
    return vec3(static_cast<float>(std::sin(t) * std::cos(phi)),
                static_cast<float>(std::sin(t) * std::sin(phi)), static_cast<float>(std::cos(t)));
}

// Two random directions on the same side of the surface (the side alternating
// with `i`), polar angles below max_theta_deg.
std::pair<vec3, vec3> same_side_pair(Rng& rng, double max_theta_deg, int i) {
    const float side = i % 2 ? 1.0f : -1.0f;
    vec3 a = spherical(max_theta_deg * rng.uniform_double(), 2.0 * kPiD * rng.uniform_double());
    vec3 b = spherical(max_theta_deg * rng.uniform_double(), 2.0 * kPiD * rng.uniform_double());
    a.z *= side;
    b.z *= side;
    return {a, b};
}

// Incident directions: normal, oblique, near-grazing, and two from the back.
std::vector<vec3> test_wos() {
    std::vector<vec3> wos;
    for (double theta : {0.0, 20.0, 45.0, 70.0, 89.0, 110.0, 160.0}) {
        wos.push_back(spherical(theta, 0.3 + theta * 0.01));
    }
    return wos;
}

struct NamedBsdf {
    std::string label;
    std::unique_ptr<Bsdf> bsdf;
};

const Spectrum kCopperish(0.95f, 0.64f, 0.54f);

std::vector<NamedBsdf> non_delta_shaders() {
    std::vector<NamedBsdf> v;
    v.push_back({"lambert", make_lambert(Spectrum(0.5f, 0.7f, 0.9f))});
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        v.push_back(
            {"conductor alpha " + std::to_string(alpha), make_conductor(kCopperish, alpha)});
    }
    v.push_back(
        {"mix", make_mix(make_lambert(Spectrum(0.8f)), make_conductor(kCopperish, 0.3f), 0.4f)});
    return v;
}

// Largest per-channel relative difference (Spectrum converts to dvec3).
double max_rel_error(const dvec3& a, const dvec3& b) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double x = a[c], y = b[c];
        const double scale = std::max(std::abs(x), std::abs(y));
        if (scale > 0.0)
            worst = std::max(worst, std::abs(x - y) / scale);
    }
    return worst;
}

double rel_error(double a, double b) {
    const double scale = std::max(std::abs(a), std::abs(b));
    return scale > 0.0 ? std::abs(a - b) / scale : 0.0;
}

dvec3 schlick(const Spectrum& f0, double cos_theta) {
    const double c = std::pow(1.0 - cos_theta, 5.0);
    return dvec3(f0) + (dvec3(1.0) - dvec3(f0)) * c;
}

// Unpolarised Fresnel reflectance from the angles (Snell + Fresnel's sine and
// tangent laws), independent of the shader's cosine form.
double fresnel_from_angles(double n1, double n2, double theta_i) {
    if (theta_i == 0.0)
        return sq((n1 - n2) / (n1 + n2));
    const double sin_t = n1 / n2 * std::sin(theta_i);
    if (sin_t >= 1.0)
        return 1.0;
    const double theta_t = std::asin(sin_t);
    const double rs = std::sin(theta_i - theta_t) / std::sin(theta_i + theta_t);
    const double rp = std::tan(theta_i - theta_t) / std::tan(theta_i + theta_t);
    return 0.5 * (rs * rs + rp * rp);
}

}  // namespace

TEST_CASE("shader names and delta flags", "[shader]") {
    CHECK(make_lambert(Spectrum(0.5f))->name() == "lambert");
    CHECK(make_conductor(Spectrum(0.5f), 0.3f)->name() == "conductor");
    CHECK(make_dielectric(1.5f, Spectrum(1.0f))->name() == "dielectric");
    CHECK(make_mix(make_lambert(Spectrum(0.5f)), make_lambert(Spectrum(0.2f)), 0.5f)->name() ==
          "mix");
    CHECK_FALSE(make_lambert(Spectrum(0.5f))->is_delta());
    CHECK_FALSE(make_conductor(Spectrum(0.5f), 2e-4f)->is_delta());
    CHECK(make_conductor(Spectrum(0.5f), 1e-4f)->is_delta());
    CHECK(make_conductor(Spectrum(0.5f), 0.0f)->is_delta());
    CHECK(make_dielectric(1.5f, Spectrum(1.0f))->is_delta());
    CHECK(
        make_mix(make_dielectric(1.5f, Spectrum(1.0f)), make_conductor(Spectrum(1.0f), 0.0f), 0.5f)
            ->is_delta());
    CHECK_FALSE(make_mix(make_lambert(Spectrum(0.5f)), make_dielectric(1.5f, Spectrum(1.0f)), 0.5f)
                    ->is_delta());
    CHECK_THROWS(make_dielectric(0.0f, Spectrum(1.0f)));
    CHECK_THROWS(make_conductor(Spectrum(1.0f), -0.1f));
    CHECK_THROWS(make_mix(make_lambert(Spectrum(0.5f)), make_lambert(Spectrum(0.5f)), 1.5f));
    CHECK_THROWS(make_mix(nullptr, make_lambert(Spectrum(0.5f)), 0.5f));
}

TEST_CASE("make_bsdf follows the glTF mapping of registry.h", "[shader]") {
    const Spectrum base(0.9f, 0.5f, 0.2f);
    const vec3 wo = spherical(35.0, 0.4), wi = spherical(50.0, 2.9);
    MaterialParams p;
    p.base_color = base;
    p.roughness = 0.6f;

    p.metallic = 0.0f;
    auto diffuse = make_bsdf(p);
    CHECK(diffuse->name() == "lambert");
    CHECK(max_rel_error(diffuse->eval(wo, wi), make_lambert(base)->eval(wo, wi)) < 1e-6);

    p.metallic = 1.0f;
    auto metal = make_bsdf(p);
    CHECK(metal->name() == "conductor");
    // alpha = roughness^2.
    CHECK(max_rel_error(metal->eval(wo, wi), make_conductor(base, 0.36f)->eval(wo, wi)) < 1e-6);
    CHECK(max_rel_error(metal->eval(wo, wi), make_conductor(base, 0.6f)->eval(wo, wi)) > 1e-2);

    p.metallic = 0.3f;
    auto blend = make_bsdf(p);
    CHECK(blend->name() == "mix");
    const Spectrum expected =
        0.7f * make_lambert(base)->eval(wo, wi) + 0.3f * make_conductor(base, 0.36f)->eval(wo, wi);
    CHECK(max_rel_error(blend->eval(wo, wi), expected) < 1e-5);

    p.roughness = 0.0f;
    p.metallic = 1.0f;
    CHECK(make_bsdf(p)->is_delta());

    p.transmission = 1.0f;
    p.ior = 1.7f;
    auto glass = make_bsdf(p);
    CHECK(glass->name() == "dielectric");
    // Normal incidence: reflection probability ((n - 1) / (n + 1))^2 shows the ior was used.
    const auto s = glass->sample(vec3(0, 0, 1), vec2(0.5f), 0.0f);
    REQUIRE(s);
    CHECK(s->pdf == Approx(sqr(0.7f / 2.7f)).epsilon(1e-5));
}

TEST_CASE("pdf integrates to at most 1, and to the fraction of samples kept", "[shader]") {
    const auto shaders = non_delta_shaders();
    constexpr int kSamples = 200000;
    for (const auto& [label, bsdf] : shaders) {
        for (const vec3& wo : test_wos()) {
            INFO(label << ", wo = (" << wo.x << ", " << wo.y << ", " << wo.z << ")");
            const double integral = integrate_sphere(
                [&](const vec3& w) { return static_cast<double>(bsdf->pdf(wo, w)); }, kThetaBins,
                kPhiBins);
            CHECK(integral > 0.0);
            CHECK(integral <= 1.0 + 1e-6);
            if (label == "lambert")
                CHECK(integral == Approx(1.0).epsilon(1e-6));
            // Samples lost below the horizon are exactly the missing mass:
            // binomial 5-sigma band plus the quadrature error.
            Rng rng(17, 0);
            int kept = 0;
            for (int i = 0; i < kSamples; ++i) {
                kept +=
                    bsdf->sample(wo, vec2(rng.uniform(), rng.uniform()), rng.uniform()).has_value();
            }
            const double fraction = static_cast<double>(kept) / kSamples;
            const double sigma = std::sqrt(std::max(integral * (1.0 - integral), 0.0) / kSamples);
            CHECK(std::abs(fraction - integral) <= 5.0 * sigma + 1e-5);
        }
    }
}

TEST_CASE("sample weight equals eval / pdf and the reported pdf equals pdf()", "[shader]") {
    const auto shaders = non_delta_shaders();
    for (const auto& [label, bsdf] : shaders) {
        for (const vec3& wo : test_wos()) {
            INFO(label << ", wo = (" << wo.x << ", " << wo.y << ", " << wo.z << ")");
            Rng rng(5, 1);
            double worst_weight = 0.0, worst_pdf = 0.0;
            int samples = 0, wrong_side = 0, deltas = 0;
            for (int i = 0; i < 4000; ++i) {
                const auto s = bsdf->sample(wo, vec2(rng.uniform(), rng.uniform()), rng.uniform());
                if (!s)
                    continue;
                ++samples;
                deltas += s->delta;
                wrong_side += (s->wi.z > 0.0f) != (wo.z > 0.0f);
                const float pdf = bsdf->pdf(wo, s->wi);
                worst_pdf = std::max(worst_pdf, rel_error(pdf, s->pdf));
                worst_weight =
                    std::max(worst_weight, max_rel_error(s->weight, bsdf->eval(wo, s->wi) / pdf));
            }
            CHECK(samples > 1000);
            CHECK(deltas == 0);
            CHECK(wrong_side == 0);
            CHECK(worst_pdf < 1e-4);
            CHECK(worst_weight < 1e-4);
        }
    }
}

TEST_CASE("eval is reciprocal for lambert and conductor", "[shader]") {
    std::vector<NamedBsdf> shaders;
    shaders.push_back({"lambert", make_lambert(Spectrum(0.5f, 0.7f, 0.9f))});
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        shaders.push_back(
            {"conductor " + std::to_string(alpha), make_conductor(kCopperish, alpha)});
    }
    Rng rng(11, 2);
    for (const auto& [label, bsdf] : shaders) {
        INFO(label);
        double worst = 0.0;
        int nonzero = 0;
        for (int i = 0; i < 2000; ++i) {
            // Both directions on one side, alternating between the sides.
            const auto [a, b] = same_side_pair(rng, 89.5, i);
            const Spectrum fab = bsdf->eval(a, b) / std::abs(b.z);
            const Spectrum fba = bsdf->eval(b, a) / std::abs(a.z);
            nonzero += !is_black(fab);
            worst = std::max(worst, max_rel_error(fab, fba));
        }
        CHECK(nonzero == 2000);
        CHECK(worst < 1e-4);
    }
}

TEST_CASE("conductor eval and pdf match the textbook GGX formulas", "[shader]") {
    // Reference in double from the angle form (Walter et al. 2007; Heitz 2014
    // for height-correlated Smith G2 and the visible-normal pdf), independent of
    // the shader's s(w) rewriting; checks D, G2, Fresnel and the pdf's G1.
    Rng rng(31, 5);
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        const auto bsdf = make_conductor(kCopperish, alpha);
        const double a2 = static_cast<double>(alpha) * static_cast<double>(alpha);
        const auto lambda = [a2](const dvec3& w) {
            const double tan2 = (1.0 - w.z * w.z) / (w.z * w.z);
            return 0.5 * (-1.0 + std::sqrt(1.0 + a2 * tan2));
        };
        double worst_eval = 0.0, worst_pdf = 0.0;
        for (int i = 0; i < 2000; ++i) {
            const auto [wo, wi] = same_side_pair(rng, 85.0, i);
            // The upper-hemisphere configuration (the shader mirrors the back side).
            const dvec3 o(wo.x, wo.y, std::abs(wo.z)), in(wi.x, wi.y, std::abs(wi.z));
            const dvec3 h = glm::normalize(o + in);
            const double cos_h = h.z, tan2_h = (1.0 - cos_h * cos_h) / (cos_h * cos_h);
            const double d = 1.0 / (kPiD * a2 * std::pow(cos_h, 4.0) * (1.0 + tan2_h / a2) *
                                    (1.0 + tan2_h / a2));
            const double g2 = 1.0 / (1.0 + lambda(o) + lambda(in));
            const double g1 = 1.0 / (1.0 + lambda(o));
            const dvec3 expected =
                schlick(kCopperish, glm::dot(o, h)) * (d * g2 / (4.0 * o.z * in.z) * in.z);
            const double expected_pdf = g1 * glm::dot(o, h) * d / o.z / (4.0 * glm::dot(o, h));
            worst_eval = std::max(worst_eval, max_rel_error(bsdf->eval(wo, wi), expected));
            worst_pdf = std::max(worst_pdf, rel_error(bsdf->pdf(wo, wi), expected_pdf));
        }
        INFO("alpha " << alpha);
        CHECK(worst_eval < 1e-4);
        CHECK(worst_pdf < 1e-4);
    }
}

TEST_CASE("conductor at normal incidence keeps 1 / (1 + alpha^2) of its samples", "[shader]") {
    // For wo = n, visible normals are distributed as D(m) cos(m); the reflected
    // direction is below the horizon iff theta_m > 45 degrees, and
    // P(tan^2 theta_m > 1) = alpha^2 / (1 + alpha^2) for GGX: the pdf integral
    // has this closed form.
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        const auto bsdf = make_conductor(kCopperish, alpha);
        const vec3 wo(0.0f, 0.0f, 1.0f);
        const double integral =
            integrate_sphere([&](const vec3& w) { return static_cast<double>(bsdf->pdf(wo, w)); },
                             kThetaBins, kPhiBins);
        const double a2 = static_cast<double>(alpha) * static_cast<double>(alpha);
        INFO("alpha " << alpha);
        CHECK(integral == Approx(1.0 / (1.0 + a2)).epsilon(1e-6));
    }
}

TEST_CASE("opaque shaders scatter nothing to the other side", "[shader]") {
    const auto shaders = non_delta_shaders();
    for (const auto& [label, bsdf] : shaders) {
        INFO(label);
        const vec3 wo = spherical(30.0, 0.2), wi = spherical(150.0, 3.0);
        CHECK(is_black(bsdf->eval(wo, wi)));
        CHECK(bsdf->pdf(wo, wi) == 0.0f);
        CHECK(is_black(bsdf->eval(wi, wo)));
        CHECK(bsdf->pdf(wi, wo) == 0.0f);
        // Mirroring: the back side sees the same BSDF as the front.
        const vec3 wo_back(wo.x, wo.y, -wo.z), wi2 = spherical(60.0, 1.0);
        const vec3 wi2_back(wi2.x, wi2.y, -wi2.z);
        CHECK(max_rel_error(bsdf->eval(wo, wi2), bsdf->eval(wo_back, wi2_back)) < 1e-6);
        CHECK(bsdf->pdf(wo, wi2) == Approx(bsdf->pdf(wo_back, wi2_back)).epsilon(1e-6));
    }
}

TEST_CASE("Monte Carlo albedo matches quadrature and energy is conserved", "[shader]") {
    // E[weight] = integral of eval over the sphere (rejected samples count 0),
    // so a sampler, pdf or weight inconsistent with eval shows up here.
    std::vector<NamedBsdf> shaders;
    shaders.push_back({"white lambert", make_lambert(Spectrum(1.0f))});
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        shaders.push_back(
            {"white conductor " + std::to_string(alpha), make_conductor(Spectrum(1.0f), alpha)});
    }
    shaders.push_back({"white mix", make_mix(make_lambert(Spectrum(1.0f)),
                                             make_conductor(Spectrum(1.0f), 0.3f), 0.4f)});
    constexpr int kSamples = 100000;
    for (const auto& [label, bsdf] : shaders) {
        for (const vec3& wo : test_wos()) {
            INFO(label << ", wo.z = " << wo.z);
            RunningStats weights;
            double max_weight = 0.0;
            Rng rng(23, 4);
            for (int i = 0; i < kSamples; ++i) {
                const auto s = bsdf->sample(wo, vec2(rng.uniform(), rng.uniform()), rng.uniform());
                const double w = s ? static_cast<double>(s->weight.x) : 0.0;
                max_weight = std::max(max_weight, w);
                weights.add(w);
            }
            const double albedo = integrate_sphere(
                [&](const vec3& w) { return static_cast<double>(bsdf->eval(wo, w).x); }, kThetaBins,
                kPhiBins);
            // Pointwise: a white lambert weight is albedo exactly; a white
            // conductor weight is G2 / G1(wo) <= 1.
            CHECK(max_weight <= 1.0 + 1e-6);
            CHECK(albedo <= 1.0 + 1e-6);
            if (label == "white lambert") {
                CHECK(weights.mean() == 1.0);
                CHECK(albedo == Approx(1.0).epsilon(1e-6));
            }
            CHECK(std::abs(weights.mean() - albedo) <= 5.0 * weights.std_error() + 1e-5);
        }
    }
}

TEST_CASE("smooth conductor is a mirror with Schlick Fresnel", "[shader]") {
    const Spectrum f0(0.9f, 0.6f, 0.1f);
    for (float alpha : {0.0f, 1e-4f}) {
        const auto bsdf = make_conductor(f0, alpha);
        for (const vec3& wo : test_wos()) {
            INFO("alpha " << alpha << ", wo.z = " << wo.z);
            const auto s = bsdf->sample(wo, vec2(0.3f, 0.8f), 0.5f);
            REQUIRE(s);
            CHECK(s->delta);
            CHECK(s->pdf == 1.0f);
            CHECK(s->wi.x == -wo.x);
            CHECK(s->wi.y == -wo.y);
            CHECK(s->wi.z == wo.z);
            CHECK(max_rel_error(s->weight, schlick(f0, std::abs(static_cast<double>(wo.z)))) <
                  1e-5);
            CHECK(is_black(bsdf->eval(wo, s->wi)));
            CHECK(bsdf->pdf(wo, s->wi) == 0.0f);
        }
    }
    // The grazing limit of Schlick is 1 for any f0.
    const auto s = make_conductor(f0, 0.0f)->sample(vec3(1.0f, 0.0f, 1e-7f), vec2(0.5f), 0.5f);
    REQUIRE(s);
    CHECK(max_rel_error(s->weight, Spectrum(1.0f)) < 1e-5);
}

TEST_CASE("dielectric: Fresnel reflection probability, Snell refraction, TIR", "[shader]") {
    constexpr int kStrata = 100000;
    const Spectrum tint(0.9f, 0.8f, 0.7f);
    const float eta = 1.5f;
    const auto glass = make_dielectric(eta, tint);
    CHECK(glass->is_delta());
    // Outside (n1 = 1, n2 = eta) and inside (n1 = eta, n2 = 1); inside beyond
    // the critical angle asin(1 / 1.5) = 41.8 degrees everything reflects.
    for (double theta :
         {0.0, 10.0, 30.0, 45.0, 60.0, 80.0, 89.0, 160.0, 145.0, 140.0, 135.0, 120.0, 95.0}) {
        const vec3 wo = spherical(theta, 0.7);
        const bool outside = theta < 90.0;
        const double n1 = outside ? 1.0 : static_cast<double>(eta);
        const double n2 = outside ? static_cast<double>(eta) : 1.0;
        const double theta_i = outside ? theta * kDeg : (180.0 - theta) * kDeg;
        const double r = fresnel_from_angles(n1, n2, theta_i);
        INFO("theta_o = " << theta << " deg, expected R = " << r);
        CHECK(is_black(glass->eval(wo, vec3(-wo.x, -wo.y, wo.z))));
        CHECK(glass->pdf(wo, vec3(-wo.x, -wo.y, wo.z)) == 0.0f);

        int reflected = 0, bad_sample = 0, bad_side = 0, bad_plane = 0;
        double worst_snell = 0.0, worst_weight = 0.0, worst_prob = 0.0;
        for (int k = 0; k < kStrata; ++k) {
            // Stratified uc: the reflected fraction is then R to within 1 / kStrata.
            const float uc = static_cast<float>((k + 0.5) / kStrata);
            const auto s = glass->sample(wo, vec2(0.5f), uc);
            if (!s || !s->delta || std::abs(glm::length(s->wi) - 1.0f) > 1e-5f) {
                ++bad_sample;
                continue;
            }
            if (s->wi.z * wo.z > 0.0f) {
                ++reflected;
                bad_plane += s->wi.x != -wo.x || s->wi.y != -wo.y || s->wi.z != wo.z;
                worst_weight = std::max(worst_weight, max_rel_error(s->weight, Spectrum(1.0f)));
                worst_prob = std::max(worst_prob, std::abs(static_cast<double>(s->pdf) - r));
            } else {
                bad_side += s->wi.z == 0.0f;
                // Snell: n1 sin(theta_i) = n2 sin(theta_t).
                const double sin_i = std::sqrt(sqr(wo.x) + sqr(wo.y));
                const double sin_t = std::sqrt(sqr(s->wi.x) + sqr(s->wi.y));
                worst_snell = std::max(worst_snell, std::abs(n1 * sin_i - n2 * sin_t));
                // The refracted ray stays in the plane of incidence, on the far side of the normal.
                bad_plane += std::abs(wo.x * s->wi.y - wo.y * s->wi.x) > 1e-6f ||
                             wo.x * s->wi.x + wo.y * s->wi.y > 0.0f;
                // Radiance scaling 1 / eta_rel^2, eta_rel = n2 / n1 (medium entered over medium
                // left).
                const dvec3 expected = dvec3(tint) * ((n1 / n2) * (n1 / n2));
                worst_weight = std::max(worst_weight, max_rel_error(s->weight, expected));
                worst_prob =
                    std::max(worst_prob, std::abs(static_cast<double>(s->pdf) - (1.0 - r)));
            }
        }
        CHECK(bad_sample == 0);
        CHECK(std::abs(static_cast<double>(reflected) / kStrata - r) <= 1.0 / kStrata + 1e-6);
        CHECK(worst_snell < 1e-6);
        CHECK(worst_weight < 1e-6);
        CHECK(worst_prob < 1e-6);
        CHECK(bad_side == 0);
        CHECK(bad_plane == 0);
        if (!outside && std::sin(theta_i) * static_cast<double>(eta) >= 1.0)
            CHECK(reflected == kStrata);
    }
    // Spot values: 4% at normal incidence; at Brewster's angle atan(1.5) Rp = 0
    // and theta_i + theta_t = 90 deg, so R = Rs / 2 = cos^2(2 theta_B) / 2.
    CHECK(glass->sample(vec3(0, 0, 1), vec2(0.5f), 0.0399f)->wi.z > 0.0f);
    CHECK(glass->sample(vec3(0, 0, 1), vec2(0.5f), 0.0401f)->wi.z < 0.0f);
    const double brewster = std::atan(1.5);
    const auto b = glass->sample(spherical(brewster / kDeg, 0.0), vec2(0.5f), 0.0f);
    REQUIRE(b);
    CHECK(static_cast<double>(b->pdf) == Approx(0.5 * sq(std::cos(2.0 * brewster))).epsilon(1e-5));
    // Refraction at normal incidence from inside: weight eta^2 (radiance spreads out).
    const auto out = glass->sample(vec3(0, 0, -1), vec2(0.5f), 0.5f);
    REQUIRE(out);
    CHECK(out->wi.z == Approx(1.0f));
    CHECK(out->weight.x == Approx(0.9f * 2.25f).epsilon(1e-6));
}

TEST_CASE("mix: component choice, uc reuse, delta components", "[shader]") {
    const Spectrum albedo(0.6f, 0.5f, 0.4f), f0(0.9f, 0.8f, 0.3f);
    SECTION("delta component keeps its weight; probability is scaled") {
        const auto m = make_mix(make_lambert(albedo), make_conductor(f0, 0.0f), 0.3f);
        CHECK_FALSE(m->is_delta());
        const vec3 wo = spherical(50.0, 1.0);
        int delta = 0;
        constexpr int kStrata = 1000;
        for (int k = 0; k < kStrata; ++k) {
            const float uc = static_cast<float>((k + 0.5) / kStrata);
            const auto s = m->sample(wo, vec2(0.37f, 0.81f), uc);
            REQUIRE(s);
            if (s->delta) {
                ++delta;
                CHECK(s->pdf == Approx(0.3f).epsilon(1e-6));
                CHECK(max_rel_error(s->weight, schlick(f0, std::cos(50.0 * kDeg))) < 1e-5);
            } else {
                // Only the lambert part is non-delta: weight = 0.7 f_a cos / (0.7 pdf_a) = albedo.
                CHECK(s->pdf ==
                      Approx(0.7f * s->wi.z * static_cast<float>(1.0 / kPiD)).epsilon(1e-5));
                CHECK(max_rel_error(s->weight, albedo) < 1e-5);
            }
        }
        CHECK(delta == 300);
    }
    SECTION("the remapped uc drives the component's own discrete choice") {
        // With uc reused without remapping, the dielectric (picked for uc < 0.5)
        // would see uc < 0.5 only and reflect far too often.
        const auto m = make_mix(make_lambert(albedo), make_dielectric(1.5f, Spectrum(1.0f)), 0.5f);
        const double theta = 75.0;
        const vec3 wo = spherical(theta, 0.0);
        const double r = fresnel_from_angles(1.0, 1.5, theta * kDeg);
        constexpr int kStrata = 100000;
        int dielectric = 0, reflected = 0;
        for (int k = 0; k < kStrata; ++k) {
            const auto s = m->sample(wo, vec2(0.2f, 0.6f), static_cast<float>((k + 0.5) / kStrata));
            REQUIRE(s);
            if (!s->delta)
                continue;
            ++dielectric;
            reflected += s->wi.z > 0.0f;
        }
        REQUIRE(dielectric == kStrata / 2);
        CHECK(std::abs(static_cast<double>(reflected) / dielectric - r) <= 2.0 / dielectric + 1e-6);
    }
}

TEST_CASE("no NaN or Inf at grazing angles", "[shader]") {
    std::vector<NamedBsdf> shaders;
    shaders.push_back({"lambert", make_lambert(Spectrum(0.8f))});
    for (float alpha : {0.0f, 2e-4f, 1e-3f, 0.05f, 0.5f, 1.0f}) {
        shaders.push_back(
            {"conductor " + std::to_string(alpha), make_conductor(kCopperish, alpha)});
    }
    shaders.push_back({"dielectric 1.5", make_dielectric(1.5f, Spectrum(1.0f))});
    shaders.push_back({"dielectric 1/1.5", make_dielectric(1.0f / 1.5f, Spectrum(1.0f))});
    shaders.push_back(
        {"mix", make_mix(make_lambert(Spectrum(0.8f)), make_conductor(kCopperish, 0.3f), 0.4f)});
    shaders.push_back({"mix delta", make_mix(make_lambert(Spectrum(0.8f)),
                                             make_conductor(kCopperish, 0.0f), 0.4f)});

    std::vector<vec3> dirs;
    for (float z : {1e-7f, -1e-7f, 1e-30f, -1e-30f, 0.0f, 1e-4f}) {
        for (double phi : {0.0, 0.5 * kPiD, 1.0, kPiD, 4.0}) {
            const float r = std::sqrt(1.0f - z * z);
            dirs.push_back(vec3(r * static_cast<float>(std::cos(phi)),
                                r * static_cast<float>(std::sin(phi)), z));
        }
    }
    dirs.push_back(vec3(0, 0, 1));
    dirs.push_back(vec3(0, 0, -1));

    for (const auto& [label, bsdf] : shaders) {
        INFO(label);
        int bad = 0;
        for (const vec3& wo : dirs) {
            for (const vec3& wi : dirs) {
                const Spectrum f = bsdf->eval(wo, wi);
                const float p = bsdf->pdf(wo, wi);
                bad += !is_finite(f) || f.x < 0.0f || f.y < 0.0f || f.z < 0.0f;
                bad += !std::isfinite(p) || p < 0.0f;
            }
            Rng rng(3, 3);
            for (int i = 0; i < 500; ++i) {
                // Include the corners of the unit square.
                vec2 u(rng.uniform(), rng.uniform());
                if (i < 4)
                    u = vec2(i % 2 ? 0x1.fffffep-1f : 0.0f, i / 2 ? 0x1.fffffep-1f : 0.0f);
                const auto s = bsdf->sample(wo, u, rng.uniform());
                if (!s)
                    continue;
                bad += !is_finite(s->wi) || std::abs(glm::length(s->wi) - 1.0f) > 1e-4f;
                bad += !is_finite(s->weight) || s->weight.x < 0.0f || s->weight.y < 0.0f ||
                       s->weight.z < 0.0f;
                bad += !std::isfinite(s->pdf) || !(s->pdf > 0.0f);
                if (!s->delta) {
                    bad +=
                        !std::isfinite(bsdf->pdf(wo, s->wi)) || !is_finite(bsdf->eval(wo, s->wi));
                }
            }
        }
        CHECK(bad == 0);
    }
}

TEST_CASE("shaders state their lobes, their reflectance hint and a refraction's eta", "[shader]") {
    const Spectrum base(0.9f, 0.5f, 0.2f);
    const auto lambert = make_lambert(base);
    CHECK(lambert->flags() == (kBsdfReflection | kBsdfDiffuse));
    CHECK_FALSE(lambert->is_delta());
    CHECK(lambert->reflectance_hint() == 0.9f);

    const auto rough = make_conductor(base, 0.3f), mirror = make_conductor(base, 0.0f);
    CHECK(rough->flags() == (kBsdfReflection | kBsdfGlossy));
    CHECK(mirror->flags() == (kBsdfReflection | kBsdfSpecular));
    CHECK_FALSE(rough->is_delta());
    CHECK(mirror->is_delta());
    CHECK(rough->reflectance_hint() == 0.9f);

    const auto glass = make_dielectric(1.5f, Spectrum(1.0f));
    CHECK(glass->flags() == (kBsdfReflection | kBsdfTransmission | kBsdfSpecular));
    CHECK(glass->is_delta());
    CHECK(glass->reflectance_hint() == 1.0f);
    // Entering (wo outside, uc above F = 0.04: refraction): eta = n_t / n_i,
    // and the radiance weight carries 1 / eta^2; leaving: the inverse.
    const auto in = glass->sample(vec3(0, 0, 1), vec2(0.5f), 0.5f);
    REQUIRE(in);
    CHECK(in->eta == Approx(1.5f));
    CHECK(in->weight.x == Approx(1.0f / 2.25f));
    const auto out = glass->sample(vec3(0, 0, -1), vec2(0.5f), 0.5f);
    REQUIRE(out);
    CHECK(out->eta == Approx(1.0f / 1.5f));
    CHECK(out->weight.x == Approx(2.25f));
    // Reflection keeps eta = 1.
    const auto back = glass->sample(vec3(0, 0, 1), vec2(0.5f), 0.0f);
    REQUIRE(back);
    CHECK(back->eta == 1.0f);

    // A mix has the union of its parts' lobes; it is a delta only if both are.
    const auto blend = make_mix(make_lambert(base), make_conductor(base, 0.0f), 0.5f);
    CHECK(blend->flags() == (kBsdfReflection | kBsdfDiffuse | kBsdfSpecular));
    CHECK_FALSE(blend->is_delta());
    CHECK(make_mix(make_conductor(base, 0.0f), make_dielectric(1.5f, base), 0.5f)->is_delta());
    CHECK(blend->reflectance_hint() == 0.9f);
}
