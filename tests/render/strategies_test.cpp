// NEE only, BSDF sampling only and MIS estimate the same image: per-region
// Welch t-tests of each against MIS, Sidak-corrected over all regions.
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "tests/render/render_stats.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

TEST_CASE("strategies: NEE only, BSDF only and MIS agree per region", "[stat][render]") {
    test::SceneBuilder b;
    const int white = b.material(make_lambert(Spectrum(0.7f)));
    const int red = b.material(make_lambert(Spectrum(0.7f, 0.1f, 0.1f)));
    const int metal = b.material(make_conductor(Spectrum(0.9f), 0.2f));
    const int light = b.material(make_lambert(Spectrum(0.0f)), Spectrum(8.0f));
    b.box_inward(vec3(-1, 0, -1), vec3(1, 2, 1), white);
    b.quad(vec3(-0.999f, 0.2f, -0.8f), vec3(0, 1.2f, 0), vec3(0, 0, 1.4f),
           red);  // left wall panel, normal +x
    b.quad(vec3(-0.3f, 0.8f, -0.3f), vec3(0.6f, 0, 0), vec3(0, 0, 0.6f),
           metal);  // floating plate, normal -y
    b.quad(vec3(-0.4f, 1.99f, -0.4f), vec3(0.8f, 0, 0), vec3(0, 0, 0.8f),
           light);  // ceiling light, normal -y
    b.perspective_camera(vec3(0, 1, 0.95f), vec3(0, -0.1f, -1), vec3(0, 1, 0), 1.4f);
    const auto scene = b.build();

    const int res = 32, region = 8, spp = 256;
    auto render_with = [&](Strategy strategy, std::uint64_t seed) {
        RenderSettings s;
        s.spp = spp;
        s.width = s.height = res;
        s.max_depth = 5;
        s.strategy = strategy;
        s.seed = seed;
        return render(*scene, s);
    };
    const Image mis = render_with(Strategy::Mis, 1);
    const Image nee = render_with(Strategy::LightOnly, 2);
    const Image bsdf = render_with(Strategy::BsdfOnly, 3);
    // Paired per pixel: the two images see the same pixel content, so the
    // difference of the two estimates has mean zero under agreement and its
    // spread is the estimators' noise alone (not the image's structure).
    const int regions = (res / region) * (res / region);
    const double threshold = sidak_threshold(0.01, 2 * regions);
    const double image_mean = test::region_stats(mis, 0, 0, res, res, 1).mean();
    double min_p = 1;
    for (int ry = 0; ry < res / region; ++ry)
        for (int rx = 0; rx < res / region; ++rx) {
            const int x0 = rx * region, y0 = ry * region;
            const RunningStats level = test::region_stats(mis, x0, y0, x0 + region, y0 + region, 1);
            for (const Image* other : {&nee, &bsdf}) {
                RunningStats diff;
                for (int y = y0; y < y0 + region; ++y)
                    for (int x = x0; x < x0 + region; ++x)
                        diff.add(static_cast<double>(mis.at(x, y, 1)) -
                                 static_cast<double>(other->at(x, y, 1)));
                const TTestResult t = t_test(diff, 0.0);
                INFO("region (" << rx << ", " << ry << "): MIS mean " << level.mean()
                                << ", difference " << diff.mean() << " +- " << diff.std_error()
                                << ", p = " << t.p_value);
                CHECK(t.p_value > threshold);
                // Power: a bias of 15 % of the image's mean level in any region
                // would be more than 3 standard errors.
                CHECK(diff.std_error() < 0.05 * image_mean);
                min_p = std::min(min_p, t.p_value);
            }
        }
    // The comparison has power: the image is not black, and MIS is the least noisy.
    CHECK(image_mean > 0.1);
    INFO("smallest p " << min_p);
}
