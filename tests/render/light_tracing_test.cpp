// Light tracing onto an irradiance plane (render/light_tracer.h) against
// paths traced from the cells (render/irradiance_plane.h): two independent
// estimators of the same irradiance, direct and one-bounce light, in both
// plane modes; and its determinism across thread counts.
#include <catch2/catch.hpp>
#include <cmath>

#include "fsdiff/render.h"
#include "render/light.h"
#include "tests/render/render_stats.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

// A point light and a spot light above a 4 m x 4 m plane at y = 0, an
// occluding plate casting a shadow on it and a wall beside it that
// reflects light onto it (Lambert; no diffraction).
std::shared_ptr<Scene> lit_plane_scene(bool hemisphere, bool light_tracing) {
    test::SceneBuilder b;
    const int grey = b.material(make_lambert(Spectrum(0.6f)));
    b.quad(vec3(-0.6f, 1.5f, -0.6f), vec3(1.2f, 0, 0), vec3(0, 0, 0.5f), grey);  // normal -y
    b.quad(vec3(1.5f, -1, -2), vec3(0, 4, 0), vec3(0, 0, 4), grey);  // wall x = 1.5, normal -x
    b.point_light(vec3(0.2f, 3, 0.1f), Spectrum(4.0f));
    b.data().lights.push_back(make_spot_light(vec3(-1, 2.5f, 0), glm::normalize(vec3(0.3f, -1, 0)),
                                              Spectrum(6.0f), 0.3f, 0.5f));
    IrradiancePlaneDesc& plane =
        b.irradiance_plane("floor", {0, 0, 0}, {0, 1, 0}, {0, 0, -1}, {4, 4}, {16, 16});
    plane.hemisphere = hemisphere;
    plane.light_tracing = light_tracing;
    return b.build();
}

Image render_plane(const Scene& scene, int spp, std::uint64_t seed, int threads = 0) {
    RenderSettings s;
    s.irradiance_plane = "floor";
    s.spp = spp;
    s.max_depth = 2;
    s.seed = seed;
    s.threads = threads;
    return render(scene, s);
}

}  // namespace

TEST_CASE("light tracing and paths from the cells estimate the same irradiance", "[stat][render]") {
    for (const bool hemisphere : {true, false}) {
        const auto from_cells = render_plane(*lit_plane_scene(hemisphere, false), 2048, 1);
        const auto from_lights = render_plane(*lit_plane_scene(hemisphere, true), 32768, 2);
        const int region = 4, regions = 16;
        const double threshold = sidak_threshold(0.01, 2 * regions);
        for (int ry = 0; ry < 4; ++ry)
            for (int rx = 0; rx < 4; ++rx) {
                RunningStats diff;
                const RunningStats level = test::region_stats(
                    from_cells, rx * region, ry * region, (rx + 1) * region, (ry + 1) * region, 0);
                for (int y = ry * region; y < (ry + 1) * region; ++y)
                    for (int x = rx * region; x < (rx + 1) * region; ++x)
                        diff.add(static_cast<double>(from_cells.at(x, y, 0)) -
                                 static_cast<double>(from_lights.at(x, y, 0)));
                const TTestResult t = t_test(diff, 0.0);
                INFO((hemisphere ? "planar" : "scalar")
                     << " region (" << rx << ", " << ry << "): from cells " << level.mean()
                     << ", difference " << diff.mean() << " +- " << diff.std_error()
                     << ", p = " << t.p_value);
                CHECK(t.p_value > threshold);
                CHECK(level.mean() > 0.0);
                CHECK(diff.std_error() < 0.05 * level.mean());  // power: a 15 % bias is 3 errors
            }
    }
}

TEST_CASE("light tracing: the same image for any thread count", "[render]") {
    const auto scene = lit_plane_scene(true, true);
    const Image one = render_plane(*scene, 64, 9, 1);
    const Image two = render_plane(*scene, 64, 9, 2);
    const Image three = render_plane(*scene, 64, 9, 3);
    CHECK(one.pixels == two.pixels);
    CHECK(one.pixels == three.pixels);
    CHECK(render_plane(*scene, 64, 10, 2).pixels != one.pixels);
}

// A light ray carries power, not radiance: entering glass at normal
// incidence it keeps (1 - F) of it, with no 1 / eta^2 (that factor is the
// radiance's, shaders/bsdf.h; render/scatter.h undoes it in importance
// transport). A directional light of irradiance E0 shines straight down on
// a glass block; a planar irradiance plane inside it, parallel to the top
// face, receives E = (1 - F) E0 with F = ((eta - 1) / (eta + 1))^2 = 0.04 for
// eta = 1.5. max_depth = 1 stops each ray at the bottom face, so light
// reflected inside the block does not come back (it would add F^2 (1 - F)).
// Paths from the cells cannot see this light at all (delta light behind a
// delta interface): light tracing is the only estimator.
TEST_CASE("light tracing into glass carries power: E = (1 - F) E0, no 1 / eta^2", "[render]") {
    test::SceneBuilder b;
    const float eta = 1.5f, e0 = 3.0f;  // e0: W m^-2
    const int glass = b.material(make_dielectric(eta, Spectrum(1.0f)));
    b.box_solid(vec3(-5, -5, -2), vec3(5, 5, 0), glass);
    b.data().lights.push_back(make_directional_light(vec3(0, 0, -1), Spectrum(e0)));
    IrradiancePlaneDesc& plane =
        b.irradiance_plane("under_glass", {0, 0, -0.5}, {0, 0, 1}, {0, 1, 0}, {2, 2}, {8, 8});
    plane.hemisphere = true;
    plane.light_tracing = true;
    const auto scene = b.build();
    RenderSettings s;
    s.irradiance_plane = "under_glass";
    s.spp = 1 << 14;  // x 64 cells: 2^20 rays, about 1 in 40 crosses the plane
    s.max_depth = 1;
    s.seed = 3;
    const Image image = render(*scene, s);
    const RunningStats cells = test::region_stats(image, 0, 0, 8, 8, 0);
    const double n = eta;
    const double f = std::pow((n - 1.0) / (n + 1.0), 2.0);
    const double expected = (1.0 - f) * static_cast<double>(e0);
    INFO("E = " << cells.mean() << " +- " << cells.std_error() << " W m^-2, expected " << expected
                << " (with 1 / eta^2: " << expected / (n * n) << ")");
    CHECK(t_test(cells, expected).p_value > 0.001);
    CHECK(cells.std_error() < 0.01 * expected);
}
