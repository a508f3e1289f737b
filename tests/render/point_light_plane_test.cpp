// A point light of intensity I at height h over a Lambertian plane of albedo
// rho, seen by an orthographic camera from above: the radiance of the plane
// at horizontal distance x from the foot of the light is
//   L = rho / pi * I * cos(theta) / r^2 = rho / pi * I * h / r^3,  r^2 = h^2 + x^2.
// Each pixel estimates the average of L over its footprint (box filter) from
// spp jittered points: the expected pixel value is that average, computed
// here by quadrature, and what remains is zero-mean jitter noise.
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "tests/support/scene_builder.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

void check_plane(const dvec3& offset, double scale) {
    const double rho = 0.6, intensity = 10.0 * scale * scale;
    const double h = 1.0 * scale, half = 1.0 * scale;
    test::SceneBuilder b;
    const int m = b.material(make_lambert(Spectrum(static_cast<float>(rho))));
    const vec3 o(offset);
    const float s = static_cast<float>(scale);
    b.quad(o + vec3(-2, 0, -2) * s, vec3(0, 0, 4) * s, vec3(4, 0, 0) * s, m);  // normal +y
    b.point_light(o + vec3(0, 1, 0) * s, Spectrum(static_cast<float>(intensity)));
    b.orthographic_camera(o + vec3(0, 5, 0) * s, vec3(0, -1, 0), vec3(0, 0, -1),
                          static_cast<float>(half));
    const auto scene = b.build();
    RenderSettings settings;
    settings.spp = 16;
    settings.width = settings.height = 64;
    settings.max_depth = 3;
    const Image img = render(*scene, settings);
    auto radiance = [&](double x, double z) {
        const double r2 = h * h + x * x + z * z;
        return rho / M_PI * intensity * h / (r2 * std::sqrt(r2));
    };
    const double pixel = 2.0 * half / 64;
    RunningStats residual;  // relative error per pixel
    double worst = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            // Pixel (x, y) covers world x in [x0, x0 + pixel], z likewise (image down = +z).
            const double x0 = -half + x * pixel, z0 = -half + y * pixel;
            double expected = 0;
            constexpr int kQ = 8;
            for (int i = 0; i < kQ; ++i)
                for (int j = 0; j < kQ; ++j)
                    expected += radiance(x0 + (i + 0.5) * pixel / kQ, z0 + (j + 0.5) * pixel / kQ);
            expected /= kQ * kQ;
            const double r = (static_cast<double>(img.at(x, y, 0)) - expected) / expected;
            residual.add(r);
            worst = std::max(worst, std::abs(r));
        }
    INFO("relative error: mean " << residual.mean() << " +- " << residual.std_error()
                                 << ", largest " << worst);
    // Unbiased: the mean residual over 4096 pixels is zero within its noise,
    // and tiny in absolute terms (a wrong cosine or 1/pi would give O(1)).
    CHECK(t_test(residual, 0.0).p_value > 1e-3);
    CHECK(std::abs(residual.mean()) < 1e-3);
    // The per-pixel jitter noise is bounded by the variation of L across a pixel (~3 %).
    CHECK(worst < 0.03);
}

}  // namespace

TEST_CASE("analytic: point light over a diffuse plane, orthographic camera", "[render]") {
    SECTION("at the origin") {
        check_plane(dvec3(0.0), 1.0);
    }
    SECTION("1e5 m from the origin (scaled by 100 to stay above float spacing)") {
        check_plane(dvec3(1e5, -3e4, 6e4), 100.0);
    }
}
