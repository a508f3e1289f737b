// Punctual lights over a Lambertian plane of albedo rho, seen by an
// orthographic camera from above. With the light at height h above the
// origin, the plane's radiance at (x, 0, z) is, with r^2 = h^2 + x^2 + z^2,
//   point:       L = rho / pi * I * h / r^3
//   spot:        L = rho / pi * I * s(cos theta) * h / r^3, cos theta = h / r,
//                s = clamp((cos theta - cos outer) / (cos inner - cos outer))^2
//   directional: L = rho / pi * E * cos(alpha)    (alpha from the normal)
// Each pixel estimates the average of L over its footprint (box filter) from
// spp jittered points: the expected pixel value is that average, computed
// here by quadrature, and what remains is zero-mean jitter noise.
#include <catch2/catch.hpp>
#include <functional>

#include "fsdiff/render.h"
#include "tests/support/scene_builder.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

enum class Kind { Point, Spot, Directional };

void check_plane(Kind kind, const dvec3& offset, double scale) {
    const double rho = 0.6, intensity = 10.0 * scale * scale, irradiance = 3.0;
    const double inner = 0.3, outer = 0.5, alpha = 0.6;
    const double h = 1.0 * scale, half = 1.0 * scale;
    test::SceneBuilder b;
    const int m = b.material(make_lambert(Spectrum(static_cast<float>(rho))));
    const vec3 o(offset);
    const float s = static_cast<float>(scale);
    b.quad(o + vec3(-2, 0, -2) * s, vec3(0, 0, 4) * s, vec3(4, 0, 0) * s, m);  // normal +y
    const vec3 light_pos = o + vec3(0, 1, 0) * s;
    const Spectrum i(static_cast<float>(intensity));
    switch (kind) {
        case Kind::Point:
            b.data().lights.push_back(make_point_light(light_pos, i));
            break;
        case Kind::Spot:
            b.data().lights.push_back(make_spot_light(light_pos, vec3(0, -1, 0), i,
                                                      static_cast<float>(inner),
                                                      static_cast<float>(outer)));
            break;
        case Kind::Directional:
            b.data().lights.push_back(
                make_directional_light(glm::normalize(vec3(-std::sin(alpha), -std::cos(alpha), 0)),
                                       Spectrum(static_cast<float>(irradiance))));
            break;
    }
    b.orthographic_camera(o + vec3(0, 5, 0) * s, vec3(0, -1, 0), vec3(0, 0, -1),
                          static_cast<float>(half));
    const auto scene = b.build();
    RenderSettings settings;
    settings.spp = 16;
    settings.width = settings.height = 64;
    settings.max_depth = 3;
    const Image img = render(*scene, settings);
    auto radiance = [&](double x, double z) {
        if (kind == Kind::Directional)
            return rho / M_PI * irradiance * std::cos(alpha);
        const double r2 = h * h + x * x + z * z, r = std::sqrt(r2);
        double falloff = 1.0;
        if (kind == Kind::Spot) {
            const double t = std::clamp(
                (h / r - std::cos(outer)) / (std::cos(inner) - std::cos(outer)), 0.0, 1.0);
            falloff = t * t;
        }
        return rho / M_PI * intensity * falloff * h / (r2 * r);
    };
    const double pixel = 2.0 * half / 64;
    RunningStats residual;  // error per pixel, relative to the largest expected value
    const double peak = radiance(0, 0);
    double worst = 0, lit = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            // Pixel (x, y) covers world x in [x0, x0 + pixel], z likewise (image down = +z).
            const double x0 = -half + x * pixel, z0 = -half + y * pixel;
            constexpr int kQ = 8;
            double expected = 0;
            for (int qi = 0; qi < kQ; ++qi)
                for (int qj = 0; qj < kQ; ++qj)
                    expected +=
                        radiance(x0 + (qi + 0.5) * pixel / kQ, z0 + (qj + 0.5) * pixel / kQ);
            expected /= kQ * kQ;
            // L's range over the pixel, on a lattice that includes edges and corners.
            double lo = 1e300, hi = 0;
            for (int qi = 0; qi <= kQ; ++qi)
                for (int qj = 0; qj <= kQ; ++qj) {
                    const double l = radiance(x0 + qi * pixel / kQ, z0 + qj * pixel / kQ);
                    lo = std::min(lo, l);
                    hi = std::max(hi, l);
                }
            lit += expected > 0;
            const double r = (static_cast<double>(img.at(x, y, 0)) - expected) / peak;
            residual.add(r);
            // A mean of jittered values of L stays within L's range over the pixel.
            worst = std::max(worst, std::abs(r) - (hi - lo) / peak);
        }
    INFO("error relative to the peak: mean " << residual.mean() << " +- " << residual.std_error()
                                             << ", worst excess over the pixel's range " << worst
                                             << "; lit pixels " << lit);
    CHECK(lit > 100);
    // Unbiased: the mean residual over 4096 pixels is zero within its noise,
    // and tiny in absolute terms (a wrong cosine or 1/pi would give O(1)).
    if (residual.std_error() > 0)
        CHECK(t_test(residual, 0.0).p_value > 1e-3);
    CHECK(std::abs(residual.mean()) < 1e-3);
    // Per pixel: within L's range over the pixel, up to float rounding.
    CHECK(worst < 1e-4);
}

}  // namespace

TEST_CASE("analytic: punctual lights over a diffuse plane, orthographic camera", "[render]") {
    SECTION("point light") {
        check_plane(Kind::Point, dvec3(0.0), 1.0);
    }
    SECTION("spot light (cone edge inside the view)") {
        check_plane(Kind::Spot, dvec3(0.0), 1.0);
    }
    SECTION("directional light at 0.6 rad") {
        check_plane(Kind::Directional, dvec3(0.0), 1.0);
    }
    SECTION("point light 1e5 m from the origin (scaled by 100 to stay above float spacing)") {
        check_plane(Kind::Point, dvec3(1e5, -3e4, 6e4), 100.0);
    }
}
