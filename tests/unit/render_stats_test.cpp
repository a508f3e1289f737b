// RenderStats' largest pixel sample and mean sample (fsdiff/render.h),
// against the image itself: with one sample per pixel every pixel is one
// sample, so the largest sample is the brightest pixel and the mean sample
// the mean pixel, exactly.
#include <algorithm>
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "render/light.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

// A point light over a grey floor seen by an orthographic camera, and a
// light-traced irradiance plane on the floor.
std::shared_ptr<Scene> lit_floor() {
    test::SceneBuilder b;
    const int grey = b.material(make_lambert(Spectrum(0.5f)));
    b.quad(vec3(-2, 0, 2), vec3(4, 0, 0), vec3(0, 0, -4), grey);  // y = 0, normal +y
    b.point_light(vec3(0.3f, 1.0f, 0.2f), Spectrum(2.0f, 1.0f, 0.5f));
    b.orthographic_camera(vec3(0, 3, 0), vec3(0, -1, 0), vec3(0, 0, -1), 2.0f);
    b.irradiance_plane("floor", {0, 0.01, 0}, {0, 1, 0}, {0, 0, -1}, {4, 4}, {8, 8}).light_tracing =
        true;
    return b.build();
}

}  // namespace

TEST_CASE("render stats: the largest and the mean pixel sample", "[render]") {
    const auto scene = lit_floor();
    RenderSettings s;
    s.spp = 1;
    s.width = 24;
    s.height = 24;
    s.max_depth = 1;
    RenderStats stats;
    const Image image = render(*scene, s, &stats);
    double largest = 0.0, sum = 0.0;
    for (std::size_t p = 0; p < image.pixels.size(); p += 3) {
        const double r = image.pixels[p], g = image.pixels[p + 1], b = image.pixels[p + 2];
        const double v = (r + g + b) / 3.0;
        largest = std::max(largest, v);
        sum += 3.0 * v;
    }
    CHECK(stats.sample_max == largest);
    CHECK(stats.sample_mean == Approx(sum / static_cast<double>(image.pixels.size())));
    CHECK(stats.sample_max > 1.5 * stats.sample_mean);  // the light's hot spot

    // More samples: the mean stays near, the largest sample can only grow.
    s.spp = 16;
    RenderStats more;
    render(*scene, s, &more);
    CHECK(more.sample_max >= stats.sample_max);
    CHECK(more.sample_mean == Approx(stats.sample_mean).epsilon(0.05));

    // A light-traced plane has no pixel samples.
    s = RenderSettings{};
    s.irradiance_plane = "floor";
    s.spp = 4;
    RenderStats traced;
    render(*scene, s, &traced);
    CHECK(traced.sample_max == 0.0);
    CHECK(traced.sample_mean == 0.0);
}
