// White furnace: inside a closed diffuse enclosure of albedo rho whose walls
// all emit radiance Le, the radiance is the same everywhere and in every
// direction: L = Le (1 + rho + ... + rho^D) for at most D bounces, Le / (1 - rho)
// without a limit. Every strategy must converge to it (one-sample t-test).
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "tests/render/render_stats.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

// A box, or a sphere of radius 1 about the origin (no corners: see the
// power check below).
std::shared_ptr<Scene> furnace(float rho, float le, bool sphere) {
    test::SceneBuilder b;
    const int m = b.material(make_lambert(Spectrum(rho)), Spectrum(le));
    if (sphere)
        b.sphere_inward(vec3(0.0f), 1.0f, 24, m);
    else
        b.box_inward(vec3(-1, -0.5f, -0.7f), vec3(1, 0.5f, 0.7f), m);
    b.perspective_camera(vec3(0.2f, 0.1f, 0.3f), vec3(0.3f, -0.2f, -1), vec3(0, 1, 0), 1.2f);
    return b.build();
}

}  // namespace

TEST_CASE("furnace: every strategy converges to Le / (1 - rho)", "[stat][render]") {
    struct Case {
        float rho;
        int max_depth;
        bool sphere;
    };
    const Case cases[] = {{0.5f, 1000, false}, {0.8f, 1000, false}, {0.5f, 2, false},
                          {0.8f, 0, false},    {0.8f, 1000, true},  {0.5f, 2, true}};
    const Strategy strategies[] = {Strategy::Mis, Strategy::LightOnly, Strategy::BsdfOnly};
    const double threshold = sidak_threshold(0.01, 18);
    const float le = 2.0f;
    for (const Case& c : cases) {
        const auto scene = furnace(c.rho, le, c.sphere);
        double expected = 0, term = le;
        for (int k = 0; k <= std::min(c.max_depth, 2000); ++k, term *= static_cast<double>(c.rho))
            expected += term;
        for (Strategy strategy : strategies) {
            RenderSettings s;
            s.spp = 64;
            s.width = s.height = 24;
            s.max_depth = c.max_depth;
            s.strategy = strategy;
            s.seed = 99;
            const Image img = render(*scene, s);
            const RunningStats st = test::region_stats(img, 0, 0, 24, 24, 0);
            const TTestResult t = t_test(st, expected);
            INFO((c.sphere ? "sphere" : "box")
                 << ", rho " << c.rho << " depth " << c.max_depth << " strategy "
                 << static_cast<int>(strategy) << ": mean " << st.mean() << " +- " << st.std_error()
                 << ", expected " << expected << ", p " << t.p_value);
            // A deterministic estimate (zero variance) must match exactly.
            if (st.std_error() == 0.0)
                CHECK(st.mean() == Approx(expected).epsilon(1e-5));
            else
                CHECK(t.p_value > threshold);
            // Power: the standard error is small enough that a bias of 5 % is
            // more than 4 standard errors (a test that lost its power fails).
            // In the box, not for light sampling alone: near a corner a light
            // sample on the other wall gives cos cos' / r^2 with an infinite
            // second moment, so its standard error has no bound (at rho 0.8,
            // seeds 1-12: 0.08 to 0.60, here 0.012 * expected = 0.12). The
            // sphere has no corners (its faces meet at 172.5 degrees, where
            // the term is ~ (pi / 24)^2 / r^2 at most): there every strategy's
            // power is checked.
            if (c.sphere || strategy != Strategy::LightOnly)
                CHECK(st.std_error() < 0.012 * expected);
        }
    }
}
