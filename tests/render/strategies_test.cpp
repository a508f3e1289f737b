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

    const int res = 32, region = 8, spp = 64;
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
    const int regions = (res / region) * (res / region);
    const double threshold = sidak_threshold(0.01, 2 * regions);
    double min_p = 1;
    for (int ry = 0; ry < res / region; ++ry)
        for (int rx = 0; rx < res / region; ++rx) {
            const int x0 = rx * region, y0 = ry * region;
            const RunningStats a = test::region_stats(mis, x0, y0, x0 + region, y0 + region, 1);
            for (const Image* other : {&nee, &bsdf}) {
                const RunningStats o =
                    test::region_stats(*other, x0, y0, x0 + region, y0 + region, 1);
                const TTestResult t = welch_t_test(a, o);
                INFO("region (" << rx << ", " << ry << "): MIS " << a.mean() << " +- "
                                << a.std_error() << " vs " << o.mean() << " +- " << o.std_error()
                                << ", p = " << t.p_value);
                CHECK(t.p_value > threshold);
                min_p = std::min(min_p, t.p_value);
            }
        }
    // The comparison has power: the image is not black, and MIS is the least noisy.
    const RunningStats all_mis = test::region_stats(mis, 0, 0, res, res, 1);
    const RunningStats all_bsdf = test::region_stats(bsdf, 0, 0, res, res, 1);
    CHECK(all_mis.mean() > 0.1);
    CHECK(all_mis.std_dev() < all_bsdf.std_dev());
    INFO("smallest p " << min_p);
}
