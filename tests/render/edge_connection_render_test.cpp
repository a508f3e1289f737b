// Edge connections in a render (render/edge_connection.h,
// render/irradiance_plane.cpp): with them (MIS with the cells' own
// directions) and without, the same irradiance in a shadow, and the share
// each strategy carried.
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "tests/render/render_stats.h"
#include "tests/support/building_scenes.h"
#include "tests/support/scene_builder.h"
#include "tests/support/stats.h"

using namespace fsdiff;

TEST_CASE("edge connections: with MIS and without, the same light around a corner",
          "[stat][render][diffraction]") {
    // A point light and cells around a building's corner, at first order
    // (max_depth 1). A wide beam (lambda = 1 m, sigma = 1 lambda) makes the
    // lobe broad enough along the edge that the cells' own directions find
    // it, so the estimator without connections converges, and connections
    // carry a large share of the light with them. (Connections alone are
    // heavy-tailed in this broad-lobe regime, where their Cauchy along the
    // edge is narrower than the lobe, so they are not compared alone: runs
    // with three seed sets gave 2.9, 3.5 and 14.9 (one firefly) against
    // 4.1-4.6 for the other two, in units of 1e-6 W m^-2.)
    test::SceneBuilder b;
    test::add_black_building(b);
    b.point_light(vec3(0, 5, -40), Spectrum(1.0f));
    // Beside the building's left side, behind its front-left corner.
    b.irradiance_plane("map", {-13, 1.5, 14}, {0, 1, 0}, {0, 0, -1}, {6, 16}, {3, 8});
    b.data().defaults.diffraction.wavelength_m = 1.0;
    b.data().defaults.diffraction.sigma_wavelengths = 1.0;
    const auto scene = b.build();
    auto render_with = [&](Connections c, std::uint64_t seed, RenderStats* stats,
                           bool diffraction = true) {
        RenderSettings s;
        s.irradiance_plane = "map";
        s.spp = 131072;
        s.max_depth = 1;
        s.seed = seed;
        s.connections = c;
        s.no_diffraction = !diffraction;
        return render(*scene, s, stats);
    };
    RenderStats with_stats, without_stats;
    const Image with = render_with(Connections::Mis, 1, &with_stats);
    const Image without = render_with(Connections::Off, 2, &without_stats);
    const Image plain = render_with(Connections::Off, 3, nullptr, false);
    INFO("carried with connections: cell light " << with_stats.carried_cell_light << ", paths "
                                                 << with_stats.carried_paths << ", connections "
                                                 << with_stats.carried_connections);
    CHECK(without_stats.carried_connections == 0.0);
    CHECK(with_stats.carried_connections > 0.0);
    CHECK(with_stats.carried_cell_light > 0.0);
    // All shadow cells as one region (their mean is that of the cells
    // nearer the shadow boundary: the deeper ones are 1e-5 as bright).
    RunningStats level, diff;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 3; ++x)
            if (plain.at(x, y, 0) == 0.0f) {  // the geometric shadow
                level.add(static_cast<double>(without.at(x, y, 0)));
                diff.add(static_cast<double>(with.at(x, y, 0)) -
                         static_cast<double>(without.at(x, y, 0)));
            }
    REQUIRE(level.count() >= 10);
    const TTestResult t = t_test(diff, 0.0);
    INFO(level.count() << " shadow cells: without " << level.mean() << ", with differs by "
                       << diff.mean() << " +- " << diff.std_error() << ", p = " << t.p_value);
    CHECK(t.p_value > 0.01);
    CHECK(level.mean() > 0.0);
    // Power: a 30 % bias is 3 standard errors; counting the connections'
    // paths twice would be about +80 % (they carry that share).
    CHECK(diff.std_error() < 0.1 * level.mean());
}

TEST_CASE("edge connections: the same image for any thread count", "[render][diffraction]") {
    // Each thread prepares the entries of the cells it samples (a cell's
    // sample ranges may run on different threads): deterministic per cell.
    test::SceneBuilder b;
    test::add_black_building(b);
    b.point_light(vec3(0, 5, -40), Spectrum(1.0f));
    b.irradiance_plane("map", {0, 1.5, 16}, {0, 1, 0}, {0, 0, -1}, {40, 20}, {12, 6});
    b.data().defaults.diffraction.wavelength_m = wavelength_of_frequency(3.5e9);
    const auto scene = b.build();
    RenderSettings s;
    s.irradiance_plane = "map";
    s.spp = 40;
    s.connections = Connections::Mis;
    s.threads = 1;
    const Image one = render(*scene, s);
    s.threads = 3;
    const Image three = render(*scene, s);
    CHECK(one.pixels == three.pixels);
}

TEST_CASE("edge connections: a cell whose centre lies inside a wall gets them",
          "[render][diffraction]") {
    // One 1 m cell straddling the building's side wall x = -10 (its centre
    // 0.2 m inside, two of its quarter points 0.05 m outside): its samples
    // outside the wall are in the shadow of the front-left corner. Prepared at the centre alone,
    // its rays to the light are blocked at once and no edge is seen: no entries, and connections
    // would carry nothing.
    test::SceneBuilder b;
    test::add_black_building(b);
    SECTION("in free space") {}
    vec3 centre(-9.8f, 1.5f, 2.0f);
    SECTION("inside a second building, standing on a ground level with its bottom face") {
        // The cell's centre 0.2 m inside the east wall of a block behind the
        // building, its part outside the block in the building's shadow. The
        // ray from the centre away from the light (down and into the block)
        // meets the block's bottom face and the ground at once, and may
        // report the ground's front face: that ray alone would call the
        // centre outside.
        const int black = b.material(make_lambert(Spectrum(0.0f)));
        b.set_diffraction(black);
        b.box_solid(vec3(-60, 0, 10), vec3(-10.2f, 15, 80), black);
        b.quad(vec3(-100, 0, -100), vec3(0, 0, 200), vec3(200, 0, 0),
               b.material(make_lambert(Spectrum(0.0f))));
        centre = vec3(-10.4f, 1.5f, 15.0f);
    }
    b.point_light(vec3(0, 5, -40), Spectrum(1.0f));
    b.irradiance_plane("map", centre, {0, 1, 0}, {0, 0, -1}, {1, 1}, {1, 1});
    b.data().defaults.diffraction.wavelength_m = wavelength_of_frequency(3.5e9);
    const auto scene = b.build();
    RenderSettings s;
    s.irradiance_plane = "map";
    s.spp = 256;
    s.connections = Connections::Mis;
    RenderStats stats;
    const Image image = render(*scene, s, &stats);
    INFO("carried: paths " << stats.carried_paths << ", connections " << stats.carried_connections);
    CHECK(stats.carried_connections > 0.0);
    CHECK(image.at(0, 0, 0) > 0.0f);
}

TEST_CASE("edge connections: a camera's, with them and without, the same image",
          "[stat][render][diffraction]") {
    // A black diffracting building on a ground lit by a point light, seen
    // from above behind its corner (the scene of the light-paths corner
    // test, with its wide beam): the ground there is lit only by
    // diffraction, through the camera paths' first vertex (the ground), a
    // bounce and a lobe; connections from the ground's pixels aim at the
    // corner. Cases: a grey ground at max_depth 2; the same at max_depth 1,
    // where the connections carry nothing (their path must have one
    // scattering event fewer than the camera's; without that, this case
    // fails); a ground that is half mirror (a mixed shader, whose delta
    // samples keep weight 1: here the mirrored rays go to the sky, where no
    // connection aims, so this case does not catch a weight given to them;
    // integrator.cpp argues it).
    struct Case {
        const char* name;
        int max_depth;
        bool mirror;
    };
    for (const Case& c :
         {Case{"grey ground, max depth 2", 2, false}, Case{"grey ground, max depth 1", 1, false},
          Case{"half-mirror ground, max depth 2", 2, true}}) {
        INFO(c.name);
        test::SceneBuilder b;
        test::add_black_building(b);
        test::add_corner_view(b, c.mirror ? make_mix(make_lambert(Spectrum(0.5f)),
                                                     make_conductor(Spectrum(0.9f), 0.0f), 0.5f)
                                          : nullptr);
        b.point_light(vec3(0, 5, -40), Spectrum(1000.0f));
        const auto scene = b.build();
        const auto run = [&](Connections connections, std::uint64_t seed, int spp,
                             RenderStats* stats, bool diffraction = true) {
            RenderSettings s;
            s.width = 16;
            s.height = 16;
            s.spp = spp;
            s.max_depth = c.max_depth;
            s.seed = seed;
            s.connections = connections;
            s.no_diffraction = !diffraction;
            return render(*scene, s, stats);
        };
        RenderStats with_stats, without_stats;
        const Image plain = run(Connections::Off, 1, 4, nullptr, false);
        // The half mirror's paths without connections are the noisiest: 4x.
        const Image without = run(Connections::Off, 2, c.mirror ? 262144 : 65536, &without_stats);
        const Image with = run(Connections::Mis, 3, 16384, &with_stats);
        INFO("carried with connections: paths " << with_stats.carried_paths << ", connections "
                                                << with_stats.carried_connections);
        CHECK(without_stats.carried_connections == 0.0);
        // The shadow (lit by diffraction only) and the lit ground, each as
        // one region: one observation per pixel (its channels share their
        // paths).
        for (const bool lit : {false, true}) {
            RunningStats level, diff;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x)
                    if ((plain.at(x, y, 0) > 0.0f) == lit) {
                        const double a = static_cast<double>(with.at(x, y, 0));
                        const double o = static_cast<double>(without.at(x, y, 0));
                        level.add(o);
                        diff.add(a - o);
                    }
            REQUIRE(level.count() >= 32);
            INFO((lit ? "lit" : "shadow")
                 << ", " << level.count() << " pixels: without " << level.mean()
                 << ", with differs by " << diff.mean() << " +- " << diff.std_error());
            const TTestResult t = t_test(diff, 0.0);
            INFO("p = " << t.p_value);
            CHECK(t.p_value > 0.01);
            CHECK(level.mean() > 0.0);
            // Power: 3 standard errors are 15 % of the level where lit, 30 %
            // in the shadow, where the paths without connections are the
            // noisy, heavy-tailed side (their standard error 9 % of the level
            // at 65 536 paths on the grey ground; on the half mirror 9-13 %
            // over seeds 1-6, hence its 262 144 paths; the connections' 0.6 %
            // at 16 384). Counting the connections' paths twice would add
            // about 100 % there; without the BSDF direction's MIS weight at
            // the first vertex the shadow reads +50 % (grey) and +78 % (half
            // mirror), and its own noise then fails this bound too.
            CHECK(diff.std_error() < (lit ? 0.05 : 0.1) * level.mean());
        }
        // At max depth 1 a connection's path may not scatter: it carries
        // nothing (the shadow's light is then lobes the camera sees).
        if (c.max_depth > 1)
            CHECK(with_stats.carried_connections > 0.0);
        else
            CHECK(with_stats.carried_connections == 0.0);
    }
}

TEST_CASE("edge connections: second order, the same light behind two walls with pairs and without",
          "[stat][render][diffraction]") {
    // A cell behind two walls 12 m apart (test::add_two_walls: a double
    // knife edge), lit only through both top edges, with a beam so wide
    // that its own paths converge at second order (max_depth 2), slowly: their relative standard
    // deviation per sample is about 600. With pairs the cell's directions also aim at the near
    // wall's top edge and the paths' first lobe draws its continuation from
    // the mixture with the relays: the mean must not change. (With the
    // lobe's own density in the place of the mixture's it is 3.6 times higher.)
    test::SceneBuilder b;
    test::add_two_walls(b);
    b.point_light(vec3(0, 5, -20), Spectrum(1.0f));
    const auto scene = b.build();
    const auto runs = [&](Connections c, int spp, std::uint64_t seed0, RenderStats* stats) {
        RunningStats r;
        for (std::uint64_t k = 0; k < 8; ++k) {
            RenderSettings s;
            s.irradiance_plane = "map";
            s.spp = spp;
            s.max_depth = 2;
            s.seed = seed0 + k;
            s.connections = c;
            r.add(static_cast<double>(render(*scene, s, k == 0 ? stats : nullptr).at(0, 0, 0)));
        }
        return r;
    };
    RenderStats pair_stats;
    const RunningStats pairs = runs(Connections::Mis, 131072, 1, &pair_stats);
    const RunningStats off = runs(Connections::Off, 8 << 20, 101, nullptr);
    const TTestResult t = welch_t_test(pairs, off);
    INFO("with pairs " << pairs.mean() << " +- " << pairs.std_error() << ", without connections "
                       << off.mean() << " +- " << off.std_error() << " (p = " << t.p_value
                       << "); connections carried " << pair_stats.carried_connections << " of "
                       << pair_stats.carried_paths + pair_stats.carried_connections);
    CHECK(pairs.mean() > 0.0);
    CHECK(pair_stats.carried_connections > 0.9 * pair_stats.carried_paths);
    CHECK(pair_stats.diffraction_stats.relayed > 0);
    CHECK(t.p_value > 0.01);
    // Power: a 30 % bias is about four standard errors of the difference.
    CHECK(std::hypot(pairs.std_error(), off.std_error()) < 0.08 * pairs.mean());
}

TEST_CASE("edge connections: relays keep the MIS of a lobe's light sampling against emitters",
          "[stat][render][diffraction]") {
    // The two walls again, with an emitting strip along the near face of
    // the far wall, just below its top edge, where the relays of the first
    // lobe (at the near wall's top edge, towards a faint point light beyond
    // the far wall that gives the cell its pairs) aim. The strip's light
    // reaches the cell at first order, by the first lobe's light sampling and
    // by its continuations that meet the strip, combined by the power
    // heuristic; with relays those continuations are drawn from the
    // mixture. With MIS and with the continuations alone (BSDF sampling
    // only: no MIS weight) the mean must be the same. (With the mixture's
    // density in the continuation's MIS weight instead of the lobe's, as a
    // first version had, it is 45 % low.)
    test::SceneBuilder b;
    test::add_two_walls(b);
    const int emitter = b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f));
    b.quad(vec3(-19, 5.9f, 0.15f), vec3(38, 0, 0), vec3(0, 2, 0), emitter);  // normal +z
    b.point_light(vec3(0, 5, -20), Spectrum(1e-6f));
    const auto scene = b.build();
    const auto runs = [&](Strategy strategy, std::uint64_t seed0, int renders, RenderStats* stats) {
        RunningStats r;
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(renders); ++k) {
            RenderSettings s;
            s.irradiance_plane = "map";
            s.spp = 16384;
            s.max_depth = 2;
            s.seed = seed0 + k;
            s.connections = Connections::Mis;
            s.strategy = strategy;
            r.add(static_cast<double>(render(*scene, s, k == 0 ? stats : nullptr).at(0, 0, 0)));
        }
        return r;
    };
    RenderStats mis_stats;
    // The continuations alone are the noisier side (about 8 % of the mean
    // over 8 renders): twice the renders.
    const RunningStats mis = runs(Strategy::Mis, 1, 8, &mis_stats);
    const RunningStats bsdf = runs(Strategy::BsdfOnly, 101, 16, nullptr);
    const TTestResult t = welch_t_test(mis, bsdf);
    INFO("MIS " << mis.mean() << " +- " << mis.std_error() << ", continuations alone "
                << bsdf.mean() << " +- " << bsdf.std_error() << " (p = " << t.p_value
                << "); relayed continuations " << mis_stats.diffraction_stats.relayed);
    CHECK(mis_stats.diffraction_stats.relayed > 0);
    CHECK(bsdf.mean() > 0.0);
    CHECK(t.p_value > 0.01);
    CHECK(std::hypot(mis.std_error(), bsdf.std_error()) < 0.1 * bsdf.mean());
}

TEST_CASE("edge connections: second order at a camera's first vertex, the ground's irradiance",
          "[stat][render][diffraction]") {
    // The two walls, with a grey square of ground (Lambert, albedo 0.5) far
    // behind both, seen from straight above by an orthographic camera that
    // images exactly that square: lit only through two edges (both top
    // edges, or round both walls' ends). The
    // camera's connections list pairs at each pixel's first hit and its
    // paths from there (the connection's and the BSDF's) get their relays
    // at their first lobe. The image's mean radiance must be the square's
    // mean irradiance times 0.5 / pi, the irradiance from a plane just above
    // it with pairs (whose mean the test above holds against the paths
    // without connections). One scattering event more for the camera: the
    // ground.
    test::SceneBuilder b;
    test::add_two_walls(b);
    b.quad(vec3(-4, 0.01f, 36), vec3(0, 0, 8), vec3(8, 0, 0),
           b.material(make_lambert(Spectrum(0.5f))));  // normal +y
    IrradiancePlaneDesc& ground =
        b.irradiance_plane("ground", {0, 0.02, 40}, {0, 1, 0}, {0, 0, -1}, {8, 8}, {1, 1});
    ground.hemisphere = true;
    b.orthographic_camera(vec3(0, 20, 40), vec3(0, -1, 0), vec3(0, 0, -1), 4.0f);
    b.point_light(vec3(0, 5, -20), Spectrum(1.0f));
    const auto scene = b.build();
    const auto runs = [&](bool camera, int spp, int renders, std::uint64_t seed0,
                          RenderStats* stats) {
        RunningStats r;
        for (int k = 0; k < renders; ++k) {
            RenderSettings s;
            if (camera) {
                s.width = 8;
                s.height = 8;
            } else {
                s.irradiance_plane = "ground";
            }
            s.spp = spp;
            s.max_depth = camera ? 3 : 2;
            s.seed = seed0 + static_cast<std::uint64_t>(k);
            s.connections = Connections::Mis;
            const Image image = render(*scene, s, k == 0 ? stats : nullptr);
            double sum = 0.0;
            for (int y = 0; y < image.height; ++y)
                for (int x = 0; x < image.width; ++x)
                    sum += static_cast<double>(image.at(x, y, 0));
            const double mean = sum / (image.width * image.height);
            r.add(camera ? mean : mean * 0.5 / static_cast<double>(kPi));
        }
        return r;
    };
    RenderStats camera_stats;
    const RunningStats camera = runs(true, 1024, 8, 1, &camera_stats);
    const RunningStats plane = runs(false, 32768, 8, 101, nullptr);
    const TTestResult t = welch_t_test(camera, plane);
    INFO("camera " << camera.mean() << " +- " << camera.std_error() << ", plane x 0.5 / pi "
                   << plane.mean() << " +- " << plane.std_error() << " (p = " << t.p_value
                   << "); relayed continuations " << camera_stats.diffraction_stats.relayed);
    CHECK(camera_stats.diffraction_stats.relayed > 0);
    CHECK(plane.mean() > 0.0);
    CHECK(t.p_value > 0.01);
    CHECK(std::hypot(camera.std_error(), plane.std_error()) < 0.08 * plane.mean());
}
