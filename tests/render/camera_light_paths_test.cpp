// A camera's light paths (render/camera_light_paths.h) against its own
// paths: the same image, per region, with every path counted once, for a
// perspective and an orthographic camera, a mirror seen by the camera and
// diffraction into a shadow; splitting at lobes against none;
// Camera::connect against Camera::generate; the same image for any thread
// count.
#include <catch2/catch.hpp>

#include <functional>

#include "core/rng.h"
#include "fsdiff/render.h"
#include "render/camera.h"
#include "render/light.h"
#include "tests/render/render_stats.h"
#include "tests/support/building_scenes.h"
#include "tests/support/scene_builder.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

double channel_mean(const Image& image, int x, int y) {
    return (static_cast<double>(image.at(x, y, 0)) + static_cast<double>(image.at(x, y, 1)) +
            static_cast<double>(image.at(x, y, 2))) /
           3.0;
}

// Per-pixel differences of two renders over square regions of `region`
// pixels: a t-test per region (Sidak over all of them) where `select`
// holds, and the power to see a 15 % bias (3 standard errors).
void check_same_image(const Image& a, const Image& b, int region,
                      const std::function<bool(int, int)>& select, const char* what) {
    const int rx_count = a.width / region, ry_count = a.height / region;
    const double threshold = sidak_threshold(0.01, rx_count * ry_count);
    int compared = 0;
    for (int ry = 0; ry < ry_count; ++ry)
        for (int rx = 0; rx < rx_count; ++rx) {
            if (!select(rx, ry))
                continue;
            RunningStats level, diff;
            for (int y = ry * region; y < (ry + 1) * region; ++y)
                for (int x = rx * region; x < (rx + 1) * region; ++x) {
                    // One observation per pixel: its channels share their paths.
                    const double va = channel_mean(a, x, y), vb = channel_mean(b, x, y);
                    level.add(va);
                    diff.add(va - vb);
                }
            const TTestResult t = t_test(diff, 0.0);
            INFO(what << ", region (" << rx << ", " << ry << "): " << level.mean()
                      << ", the other differs by " << diff.mean() << " +- " << diff.std_error()
                      << ", p = " << t.p_value);
            CHECK(t.p_value > threshold);
            CHECK(level.mean() > 0.0);
            CHECK(diff.std_error() < 0.05 * level.mean());
            ++compared;
        }
    CHECK(compared > 0);
}

// A grey floor and back wall lit by a point light and a spot light, a
// plate casting a shadow, and a mirror (a delta shader: light paths cannot
// connect through it, so what the camera sees in it stays the camera's).
// The mirror stands under a lid that hides it from both lights: a mirror
// they lit would cast caustics, which light paths find and camera paths
// cannot (a delta bounce towards a point light).
std::shared_ptr<Scene> lit_room(bool orthographic) {
    test::SceneBuilder b;
    const int grey = b.material(make_lambert(Spectrum(0.6f, 0.5f, 0.4f)));
    const int mirror = b.material(make_conductor(Spectrum(0.9f), 0.0f));
    b.quad(vec3(-4, 0, -2), vec3(0, 0, 8), vec3(8, 0, 0), grey);                 // floor y = 0, up
    b.quad(vec3(-4, 0, -2), vec3(8, 0, 0), vec3(0, 4, 0), grey);                 // back wall z = -2
    b.quad(vec3(-0.6f, 1.2f, -0.6f), vec3(1.2f, 0, 0), vec3(0, 0, 0.5f), grey);  // plate, down
    b.quad(vec3(1.5f, 0, -1.5f), vec3(0, 0, 1.0f), vec3(0, 0.5f, 0), mirror);    // x = 1.5, -x
    b.box_solid(vec3(0.9f, 0.55f, -1.6f), vec3(1.6f, 0.6f, -0.3f), grey);        // its lid
    b.point_light(vec3(0.2f, 2.5f, 0.3f), Spectrum(4.0f));
    b.data().lights.push_back(make_spot_light(vec3(-1, 2.5f, 0), glm::normalize(vec3(0.3f, -1, 0)),
                                              Spectrum(6.0f), 0.3f, 0.5f));
    const vec3 eye(0.3f, 1.5f, 3), forward = glm::normalize(vec3(0.2f, -0.5f, -1));
    if (orthographic)
        b.orthographic_camera(eye, forward, vec3(0, 1, 0), 1.6f);
    else
        b.perspective_camera(eye, forward, vec3(0, 1, 0), 0.9f);
    return b.build();
}

Image render_camera(const Scene& scene, LightPaths light_paths, int spp, std::uint64_t seed,
                    int max_depth, int threads = 0, RenderStats* stats = nullptr) {
    RenderSettings s;
    s.width = 32;
    s.height = 32;
    s.spp = spp;
    s.max_depth = max_depth;
    s.seed = seed;
    s.threads = threads;
    s.light_paths = light_paths;
    return render(scene, s, stats);
}

}  // namespace

TEST_CASE("a camera's light paths and its own paths see the same room", "[stat][render]") {
    for (const bool orthographic : {false, true}) {
        const auto scene = lit_room(orthographic);
        RenderStats all_stats;
        const Image own = render_camera(*scene, LightPaths::Off, 2048, 1, 3);
        const Image all = render_camera(*scene, LightPaths::All, 2048, 2, 3, 0, &all_stats);
        INFO((orthographic ? "orthographic" : "perspective")
             << ": carried by paths " << all_stats.carried_paths << ", by light paths "
             << all_stats.carried_light_paths);
        CHECK(all_stats.carried_light_paths > 0.0);
        CHECK(all_stats.carried_paths > 0.0);  // the mirror's view
        check_same_image(
            own, all, 4, [](int, int) { return true; },
            orthographic ? "orthographic" : "perspective");
        // The four corner regions pooled: a wrong power of cos theta in the
        // perspective importance would be off by up to 13 % there.
        RunningStats level, diff;
        for (const int ry : {0, 7})
            for (const int rx : {0, 7})
                for (int y = ry * 4; y < (ry + 1) * 4; ++y)
                    for (int x = rx * 4; x < (rx + 1) * 4; ++x) {
                        level.add(channel_mean(own, x, y));
                        diff.add(channel_mean(own, x, y) - channel_mean(all, x, y));
                    }
        INFO("corners: " << level.mean() << ", light paths differ by " << diff.mean() << " +- "
                         << diff.std_error());
        CHECK(t_test(diff, 0.0).p_value > 0.01);
        CHECK(diff.std_error() < 0.03 * level.mean());
    }
}

TEST_CASE("Camera::connect inverts Camera::generate", "[render]") {
    for (const bool orthographic : {false, true}) {
        CameraDesc desc;
        desc.orthographic = orthographic;
        desc.yfov = 0.9f;
        desc.ymag = 1.5f;
        desc.znear = 0.2f;
        desc.to_world =
            test::look_along(vec3(1, 2, 3), glm::normalize(vec3(0.3f, -0.4f, -1)), vec3(0, 1, 0));
        const Camera camera(desc, 40, 30);
        Rng rng(3, 4);
        for (int i = 0; i < 200; ++i) {
            const vec2 raster(40.0f * rng.uniform(), 30.0f * rng.uniform());
            const CameraRay ray = camera.generate(raster);
            const vec3 x = ray.o + ray.d * (0.5f + 10.0f * rng.uniform());
            CameraConnection c;
            REQUIRE(camera.connect(x, c));
            CHECK(c.raster.x == Approx(raster.x).margin(1e-3));
            CHECK(c.raster.y == Approx(raster.y).margin(1e-3));
            CHECK(glm::dot(c.w, -ray.d) == Approx(1.0f).margin(1e-5));
            CHECK(glm::length(c.target - ray.o) < 1e-4f);  // the camera ray's start
            CHECK(c.importance > 0.0f);
        }
        // Nearer than znear, and outside the image: not seen.
        CameraConnection c;
        const CameraRay centre = camera.generate(vec2(20, 15));
        CHECK_FALSE(camera.connect(centre.o - centre.d * 0.1f, c));
        const CameraRay outside = camera.generate(vec2(-5, 15));
        CHECK_FALSE(camera.connect(outside.o + outside.d * 3.0f, c));
    }
}

TEST_CASE("a camera's light paths: light bent around a corner, every path counted once",
          "[stat][render][diffraction]") {
    // A black diffracting building on a grey ground lit by a point light,
    // seen from above behind its corner: the ground there is lit only by
    // diffraction. A wide beam (lambda = 1 m, sigma = 1 lambda) makes the
    // lobe broad enough that camera paths (ground, bounce, lobe, light
    // sampling) converge too. max_depth 2: one bounce and one diffraction.
    test::SceneBuilder b;
    test::add_black_building(b);
    test::add_corner_view(b);
    // A spot light aimed past the corner at the ground the camera sees,
    // so that a good share of the light rays land in view.
    b.data().lights.push_back(make_spot_light(vec3(0, 5, -40), glm::normalize(vec3(-14, -5, 52)),
                                              Spectrum(1.0f), 0.2f, 0.25f));
    b.data().defaults.diffraction.far_field_wavelengths = 0.0;
    const auto scene = b.build();
    const auto run = [&](LightPaths lp, std::uint64_t seed, RenderStats* stats = nullptr,
                         bool diffraction = true, int spp = 4096, int splits = 4) {
        RenderSettings s;
        s.width = 16;
        s.height = 16;
        s.spp = spp;
        s.max_depth = 2;
        s.seed = seed;
        s.light_paths = lp;
        s.light_lobe_splits = splits;
        s.no_diffraction = !diffraction;
        return render(*scene, s, stats);
    };
    RenderStats d_stats;
    const Image plain = run(LightPaths::Off, 1, nullptr, false);
    const Image off = run(LightPaths::Off, 2, nullptr, true, 16384);
    const Image diffracted = run(LightPaths::Diffracted, 3, &d_stats);
    const Image all = run(LightPaths::All, 4);
    const Image unsplit = run(LightPaths::Diffracted, 5, nullptr, true, 4096, 1);
    INFO("diffracted: carried by paths " << d_stats.carried_paths << ", by light paths "
                                         << d_stats.carried_light_paths);
    CHECK(d_stats.carried_light_paths > 0.0);
    CHECK(d_stats.carried_paths > d_stats.carried_light_paths);  // the lit ground's
    const auto lit = [&](int rx, int ry) {
        for (int y = ry * 4; y < (ry + 1) * 4; ++y)
            for (int x = rx * 4; x < (rx + 1) * 4; ++x)
                if (plain.at(x, y, 0) == 0.0f)
                    return false;
        return true;
    };
    // The geometric shadow, lit by diffraction only, as one region: its
    // deepest pixels get 1e-2 of the light at its boundary.
    const auto shadow = [&](const Image& first, const Image& second, RunningStats& level,
                            RunningStats& diff) {
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x)
                if (plain.at(x, y, 0) == 0.0f) {
                    level.add(channel_mean(second, x, y));
                    diff.add(channel_mean(first, x, y) - channel_mean(second, x, y));
                }
    };
    {
        // Light paths for the diffracted paths or for all: the same integrand (lobes built along
        // the light's direction of travel), region by region where lit, as one region in the
        // shadow.
        check_same_image(diffracted, all, 4, lit, "diffracted vs all, lit");
        RunningStats level, diff;
        shadow(all, diffracted, level, diff);
        REQUIRE(level.count() >= 32);
        const TTestResult t = t_test(diff, 0.0);
        INFO(level.count() << " shadow pixels: diffracted " << level.mean() << ", all differs by "
                           << diff.mean() << " +- " << diff.std_error() << ", p = " << t.p_value);
        CHECK(t.p_value > 0.01);
        CHECK(level.mean() > 0.0);
        CHECK(diff.std_error() < 0.1 * level.mean());
    }
    {
        // Splitting at lobes (4 directions, a quarter of the power each)
        // against none: the same image.
        check_same_image(unsplit, diffracted, 4, lit, "unsplit vs split, lit");
        RunningStats level, diff;
        shadow(unsplit, diffracted, level, diff);
        const TTestResult t = t_test(diff, 0.0);
        INFO(level.count() << " shadow pixels: split " << level.mean() << ", unsplit differs by "
                           << diff.mean() << " +- " << diff.std_error() << ", p = " << t.p_value);
        CHECK(t.p_value > 0.01);
        CHECK(diff.std_error() < 0.1 * level.mean());
    }
    {
        // Against camera paths alone: the same where lit, within the
        // lobe's reciprocity in the shadow.
        check_same_image(off, diffracted, 4, lit, "off vs diffracted, lit");
        // Camera paths build their lobes along their own direction, from
        // the building's side face; light paths from its front face: two
        // integrands, as far apart as the lobe is from reciprocal (measured
        // up to 3.0 dB at 0.6 rad, tests/unit/lobe_reciprocity_test.cpp).
        // Measured: camera paths 17 % (0.8 dB) darker, +- 5 %.
        RunningStats level, diff;
        shadow(off, diffracted, level, diff);
        const double ratio = (level.mean() + diff.mean()) / level.mean();
        INFO(level.count() << " shadow pixels: with light paths " << level.mean()
                           << ", camera paths alone " << ratio << " times that, +- "
                           << diff.std_error() / level.mean());
        CHECK(diff.std_error() < 0.1 * level.mean());
        CHECK(ratio > 0.5);  // 3 dB
        CHECK(ratio < 2.0);
    }
}

TEST_CASE("a camera's light paths: the same image for any thread count", "[render]") {
    const auto scene = lit_room(false);
    const Image one = render_camera(*scene, LightPaths::All, 16, 9, 3, 1);
    const Image two = render_camera(*scene, LightPaths::All, 16, 9, 3, 2);
    const Image three = render_camera(*scene, LightPaths::All, 16, 9, 3, 3);
    CHECK(one.pixels == two.pixels);
    CHECK(one.pixels == three.pixels);
    CHECK(render_camera(*scene, LightPaths::All, 16, 10, 3, 2).pixels != one.pixels);
}
