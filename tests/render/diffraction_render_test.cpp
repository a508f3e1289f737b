// Diffraction in the renderer (render/diffraction_vertex.h): the energy
// each diffracting vertex passes on, where diffracted rays start, the
// cases where the diffraction code must change nothing, and a radio scene
// (one building, a transmitter at 3.5 GHz, an irradiance plane behind it).
#include <catch2/catch.hpp>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/rng.h"
#include "core/warp.h"
#include "fsdiff/render.h"
#include "render/diffraction_vertex.h"
#include "render/integrator.h"
#include "tests/render/render_stats.h"
#include "tests/support/building_scenes.h"
#include "tests/support/plane_quadrature.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

constexpr double kRadioWavelength = wavelength_of_frequency(3.5e9);  // m

// A 20 m x 15 m x 10 m building (x in [-10, 10], y in [0, 15], z in
// [-5, 5]), a transmitter 40 m in front of it (-z) at 10 m height, and a
// 40 m x 40 m horizontal plane at 1.5 m height behind it (z from 6 to 46,
// row 0 nearest the building). The transmitter is a point light, or a
// 40 m x 30 m emitter facing the building, which hides it wholly from the
// plane's centre and which lobe sampling can hit.
std::shared_ptr<Scene> radio_scene(int cells, bool area_light) {
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.2f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(-10, 0, -5), vec3(10, 15, 5), wall);
    if (area_light) {
        const int emitter = b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f));
        b.quad(vec3(-20, 0, -40), vec3(40, 0, 0), vec3(0, 30, 0), emitter);  // normal +z
    } else {
        b.point_light(vec3(0, 10, -40), Spectrum(1.0f));
    }
    b.irradiance_plane("map", {0, 1.5, 26}, {0, 1, 0}, {0, 0, -1}, {40, 40}, {cells, cells});
    b.data().defaults.diffraction.wavelength_m = kRadioWavelength;
    return b.build();
}

// Whether p lies inside the closed meshes of `scene`: the parity of the
// crossings of a ray from p in a fixed, generic direction (the solids must
// be disjoint: coincident faces would be counted once).
bool inside_closed_geometry(const detail::SceneData& scene, const glm::dvec3& p) {
    const vec3 dir = glm::normalize(vec3(0.5773f, 0.6110f, 0.5415f));
    vec3 o(p);
    int crossings = 0;
    for (int i = 0; i < 64; ++i) {
        const RayHit hit = scene.bvh.intersect(o, dir);
        if (!hit.valid())
            break;
        ++crossings;
        o = o + (hit.t * 1.0001f + 1e-5f) * dir;
    }
    return crossings % 2 == 1;
}

}  // namespace

TEST_CASE("diffraction: each vertex passes on int g + (1 - D) rho of the light it intercepts",
          "[stat][render][diffraction]") {
    // A white furnace (background radiance 1, no lights), one bounce: a ray
    // that hits a thin diffracting plate near its straight edge returns, in
    // expectation, the lobe's true diffracted fraction int g (quadrature of
    // eval, independent of the sampler, the exit points and the lobe choice)
    // plus the shader's share (1 - D) rho (a Lambert plate of albedo rho sees
    // radiance 1 everywhere).
    const double wavelength = 0.01, sigma = 25 * wavelength;  // m
    for (const float rho : {0.0f, 0.5f, 1.0f}) {
        test::SceneBuilder b;
        const int plate = b.material(make_lambert(Spectrum(rho)));
        b.set_diffraction(plate);
        b.data().materials[static_cast<std::size_t>(plate)].reflectance_hint = rho;
        b.box_solid(vec3(-2, -2, -1e-4f), vec3(0, 2, 0), plate);  // its edge: x = 0
        b.data().background = Spectrum(1.0f);
        b.data().defaults.diffraction.wavelength_m = wavelength;
        const auto scene = b.build();
        const detail::SceneData& sd = scene->data();
        const DiffractionConfig config = resolve_diffraction(sd.defaults.diffraction);
        IntegratorSettings settings;
        settings.max_depth = 1;
        settings.diffraction = &config;

        for (const double x : {-0.05, -0.2, -0.45}) {
            const vec3 o(static_cast<float>(x), 0.1f, -10.0f), d(0, 0, 1);
            diffraction::Lobe lobe;
            DiffractionCounters dc;
            REQUIRE(build_lobe(*sd.footprint, config, glm::dvec3(o.x, o.y, -1e-4), glm::dvec3(d),
                               lobe, dc));
            const double k = lobe.aperture().k;
            const double integral_g =
                test::integrate_disk([&](const glm::dvec2& xi) { return lobe.eval(xi); }, 1.0,
                                     1.0 / (k * sigma), 60, 64, 1e-10, 6);
            const double dr = std::clamp(lobe.diffracted_ratio(), 0.0, 1.0);
            const double expected = integral_g + (1.0 - dr) * static_cast<double>(rho);

            RunningStats s;
            RayCounters rays;
            for (int i = 0; i < 20000; ++i) {
                Rng rng = Rng::for_sample(7, static_cast<std::uint64_t>(x * -1000), i);
                s.add(static_cast<double>(trace_path(sd, settings, o, d, rng, rays, &dc).y));
            }
            INFO("rho " << rho << " x " << x << ": mean " << s.mean() << " +- " << s.std_error()
                        << ", expected int g " << integral_g << " + (1 - D) rho, D " << dr
                        << ", no exit " << dc.no_exit);
            CHECK(std::abs(s.mean() - expected) < 4.0 * s.std_error() + 1e-3 * expected);
            CHECK(s.std_error() < 0.02 * expected);  // power: 2 % of the value
            // The vertex creates no energy: its albedo is at most 1.
            CHECK(expected <= 1.0);
            CHECK(dc.no_exit == 0);
        }
    }
}

namespace {

struct ExitCounts {
    int lobes = 0, exits = 0, inside = 0, missing = 0;
};

// Beams from random points outside the solids in random directions, at
// their first hit; 8 exit points per lobe, each tested for being inside
// any solid (ray parity through the real BVH).
ExitCounts sample_exit_points(const detail::SceneData& sd, int rays) {
    DiffractionParameters params;
    params.wavelength_m = kRadioWavelength;
    const DiffractionConfig config = resolve_diffraction(params);
    Rng rng = Rng::for_sample(11, 0, 0);
    DiffractionCounters dc;
    ExitCounts n;
    for (int i = 0; i < rays; ++i) {
        const vec3 o(-50 + 100 * rng.uniform(), -10 + 50 * rng.uniform(),
                     -50 + 100 * rng.uniform());
        const vec3 d = square_to_uniform_sphere(vec2(rng.uniform(), rng.uniform()));
        if (inside_closed_geometry(sd, glm::dvec3(o)))
            continue;
        const RayHit hit = sd.bvh.intersect(o, d);
        if (!hit.valid())
            continue;
        diffraction::Lobe lobe;
        if (!build_lobe(*sd.footprint, config, glm::dvec3(o + hit.t * d), glm::dvec3(d), lobe, dc))
            continue;
        ++n.lobes;
        for (int j = 0; j < 8; ++j) {
            const auto x = lobe.sample_exit_point(rng.uniform(), {rng.uniform(), rng.uniform()});
            if (!x) {
                ++n.missing;
                continue;
            }
            ++n.exits;
            if (inside_closed_geometry(sd, *x)) {
                ++n.inside;
                INFO("exit point " << x->x << " " << x->y << " " << x->z << " is inside");
                CHECK(false);
            }
        }
    }
    return n;
}

}  // namespace

TEST_CASE("diffraction: no diffracted ray starts inside geometry", "[render][diffraction]") {
    SECTION("a lone solid: every lobe has an exit point") {
        test::SceneBuilder b;
        const int m = b.material(make_lambert(Spectrum(0.5f)));
        b.set_diffraction(m);
        b.box_solid(vec3(-10, 0, -5), vec3(10, 15, 5), m);
        const auto scene = b.build();
        const ExitCounts n = sample_exit_points(scene->data(), 8000);
        INFO("lobes " << n.lobes << ", exit points " << n.exits << ", none found " << n.missing);
        CHECK(n.lobes > 150);
        CHECK(n.inside == 0);
        CHECK(n.missing == 0);
    }
    SECTION("at 550 nm, 10 m from the origin: exit points stay outside once rounded to float") {
        // Pieces of sigma / 2 = 7 um pushed out by 1 % are 0.07 um, below
        // half a float ulp at 10 m (0.5 um): the push must grow to keep the
        // float point outside.
        test::SceneBuilder b;
        const int m = b.material(make_lambert(Spectrum(0.5f)));
        b.set_diffraction(m);
        const vec3 lo(9.5f, 9.5f, 9.5f), hi(10.5f, 10.5f, 10.5f);
        b.box_solid(lo, hi, m);
        const auto scene = b.build();
        const detail::SceneData& sd = scene->data();
        DiffractionParameters params;
        params.wavelength_m = 550e-9;
        const DiffractionConfig config = resolve_diffraction(params);
        Rng rng = Rng::for_sample(12, 0, 0);
        DiffractionCounters dc;
        int lobes = 0, inside = 0;
        for (int i = 0; i < 3000 && lobes < 300; ++i) {
            // A target on the face z = hi within R_f of its edge y = hi, seen
            // from a direction for which that edge is a silhouette (the face
            // y = hi faces away).
            const float r = static_cast<float>(config.footprint_radius());
            const vec3 target(lo.x + (hi.x - lo.x) * rng.uniform(), hi.y - r * rng.uniform(), hi.z);
            vec3 d = square_to_uniform_sphere(vec2(rng.uniform(), rng.uniform()));
            d.y = std::abs(d.y);
            d.z = -std::abs(d.z);
            const vec3 o = target - 2.0f * d;
            const RayHit hit = sd.bvh.intersect(o, d);
            if (!hit.valid())
                continue;
            diffraction::Lobe lobe;
            if (!build_lobe(*sd.footprint, config, glm::dvec3(o + hit.t * d), glm::dvec3(d), lobe,
                            dc))
                continue;
            ++lobes;
            for (int j = 0; j < 8; ++j) {
                const auto x =
                    lobe.sample_exit_point(rng.uniform(), {rng.uniform(), rng.uniform()});
                if (!x)
                    continue;
                const vec3 xf(*x);  // as the renderer uses it
                if (inside_closed_geometry(sd, glm::dvec3(xf)))
                    ++inside;
            }
        }
        INFO("lobes " << lobes);
        CHECK(lobes >= 300);
        CHECK(inside == 0);
    }
    SECTION("solids side by side: one's outline can hide behind another") {
        test::SceneBuilder b;
        const int m = b.material(make_lambert(Spectrum(0.5f)));
        b.set_diffraction(m);
        b.box_solid(vec3(-10, 0, -5), vec3(10, 15, 5), m);
        b.box_solid(vec3(12, 0, -3), vec3(18, 25, 3), m);  // a tower 2 m beside it
        // A block above the roof (not touching it: the parity test cannot
        // count crossings through coincident faces).
        b.box_solid(vec3(-3, 15.5f, -2), vec3(3, 18, 2), m);
        b.box_solid(vec3(-4, -4, -4), vec3(4, 4, 4), m);
        // Rotate the last box about a generic axis and move it off to the side.
        const glm::mat3 r = glm::mat3(glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0.3f, 1, 0.2f)));
        for (vec3& p : b.data().meshes.back().positions)
            p = r * p + vec3(-25, 8, 10);
        const auto scene = b.build();
        const ExitCounts n = sample_exit_points(scene->data(), 20000);
        INFO("lobes " << n.lobes << ", exit points " << n.exits << ", none found " << n.missing);
        CHECK(n.lobes > 500);
        CHECK(n.inside == 0);
        // Measured 5.8 % (docs/DIFFRACTION.md): draws on edges hidden behind
        // another solid's projection are redrawn, up to 64 times.
        CHECK(n.missing < 0.1 * (n.exits + n.missing));
    }
}

TEST_CASE("diffraction: footprints without edges render identically with and without it",
          "[render][diffraction]") {
    // A 100 m diffracting floor seen in its middle at 500 nm (R_f = 37.5 um):
    // every footprint query finds no candidate edge, uses no random number,
    // and the image is bit-identical to the one rendered with diffraction off.
    test::SceneBuilder b;
    const int floor = b.material(make_lambert(Spectrum(0.6f)));
    b.set_diffraction(floor);
    b.quad(vec3(-50, 0, -50), vec3(0, 0, 100), vec3(100, 0, 0), floor);  // normal +y
    b.point_light(vec3(0.5f, 3, 0.2f), Spectrum(5.0f));
    b.perspective_camera(vec3(0, 2, 2), vec3(0, -1, -1), vec3(0, 1, 0), 0.8f);
    b.data().defaults.diffraction.wavelength_m = 500e-9;
    const auto scene = b.build();
    RenderSettings s;
    s.spp = 8;
    s.width = s.height = 24;
    s.max_depth = 4;
    RenderStats on_stats;
    const Image on = render(*scene, s, &on_stats);
    s.no_diffraction = true;
    RenderStats off_stats;
    const Image off = render(*scene, s, &off_stats);
    CHECK(on_stats.diffraction);
    CHECK_FALSE(off_stats.diffraction);
    CHECK(on_stats.diffraction_stats.footprint_queries > 1000);
    CHECK(on_stats.diffraction_stats.footprint_skips ==
          on_stats.diffraction_stats.footprint_queries);
    CHECK(on_stats.diffraction_stats.lobes == 0);
    CHECK(on.pixels == off.pixels);
}

TEST_CASE("diffraction: a scene without diffracting materials runs the plain path tracer",
          "[render][diffraction]") {
    test::SceneBuilder b;
    const int white = b.material(make_lambert(Spectrum(0.7f)));
    const int light = b.material(make_lambert(Spectrum(0.0f)), Spectrum(5.0f));
    b.box_inward(vec3(-1, 0, -1), vec3(1, 2, 1), white);
    b.quad(vec3(-0.3f, 1.99f, -0.3f), vec3(0.6f, 0, 0), vec3(0, 0, 0.6f), light);
    b.perspective_camera(vec3(0, 1, 0.95f), vec3(0, -0.1f, -1), vec3(0, 1, 0), 1.2f);
    const auto scene = b.build();
    CHECK(scene->data().footprint == nullptr);
    RenderSettings s;
    s.spp = 4;
    s.width = s.height = 16;
    RenderStats stats;
    const Image with_flag_default = render(*scene, s, &stats);
    CHECK_FALSE(stats.diffraction);
    CHECK(stats.diffraction_stats.footprint_queries == 0);
    s.no_diffraction = true;
    s.diffraction.wavelength_m = 1e-3;  // parameters of a render that has nothing to diffract
    CHECK(render(*scene, s).pixels == with_flag_default.pixels);
}

TEST_CASE("radio: diffraction fills the shadow behind a building", "[render][diffraction]") {
    const int cells = 16;
    const auto scene = radio_scene(cells, false);
    RenderSettings s;
    s.irradiance_plane = "map";
    s.spp = 512;
    s.max_depth = 3;
    // Edge connections: without them the cells near the shadow boundary are
    // heavy-tailed (single cells reached 4 and 12 times free space at some
    // seeds).
    s.connections = Connections::Mis;
    RenderStats on_stats;
    const Image on = render(*scene, s, &on_stats);
    s.no_diffraction = true;
    const Image off = render(*scene, s);
    REQUIRE(on.channels() == 1);
    REQUIRE(on.width == cells);
    // The geometric shadow at 1.5 m height: the transmitter (0, 10, -40)
    // is below the roof, so the shadow is bounded by the lines through the
    // building's front corners (+-10, -5): |x| < 10 (z + 40) / 35.
    int shadow_cells = 0, filled = 0;
    for (int y = 0; y < cells; ++y)
        for (int x = 0; x < cells; ++x) {
            const double cx = -20 + 40 * (x + 0.5) / cells, cz = 6 + 40 * (y + 0.5) / cells;
            if (std::abs(cx) > 10 * (cz + 40) / 35 - 2.5)  // at least one cell inside
                continue;
            ++shadow_cells;
            CHECK(off.at(x, y, 0) == 0.0f);
            filled += on.at(x, y, 0) > 0.0f ? 1 : 0;
            // Weaker than free space by more than 3 dB. (Not 10 dB, the
            // knife-edge loss 2.5 m inside the boundary here: the FSD model
            // is about 6 dB brighter than a knife edge near the boundary,
            // docs/KNIFE_EDGE.md; measured at (18.75, 34.75) with 2000
            // paths per cell, 0.26 of free space, +- 0.2 %.)
            // So beside the building (one diffraction, at a vertical
            // edge). Straight behind it paths need two diffractions (or
            // the model's projection through it), found by chance and
            // still heavy-tailed (issue 11): there only that no cell is
            // brighter than free space (in any model the shadow is darker;
            // measured at this seed: up to 0.79 of it).
            const double r2 = cx * cx + 8.5 * 8.5 + (cz + 40) * (cz + 40);
            CHECK(static_cast<double>(on.at(x, y, 0)) < (std::abs(cx) > 10.0 ? 0.5 : 1.0) / r2);
        }
    const auto& d = on_stats.diffraction_stats;
    INFO("shadow cells " << shadow_cells << ", filled " << filled << "; lobes " << d.lobes
                         << ", edges per lobe " << double(d.lobe_edges) / double(d.lobes)
                         << ", no exit point " << d.no_exit_point);
    CHECK(shadow_cells > 100);
    CHECK(filled > 0.8 * shadow_cells);
    CHECK(d.no_exit_point < 0.03 * d.diffracted);
}

TEST_CASE("diffraction: at one vertex, NEE through the lobe, lobe sampling and MIS agree",
          "[stat][render][diffraction]") {
    // A fixed ray hits a thin diffracting plate 0.2 m inside its straight
    // edge (x = 0) at 3.5 GHz; an emitter beyond the plate, off the ray's
    // straight continuation by a few lobe widths, is lit only through the
    // lobe. The three strategies estimate the same light; each pair of
    // means is t-tested (Welch), Sidak-corrected over all comparisons.
    struct Placement {
        const char* name;
        vec3 corner, u, v;  // the emitter, facing -z (towards the plate)
    };
    const Placement placements[] = {
        {"beyond the edge, 1.5 deg", vec3(0.3f, -0.4f, 20), vec3(0, 0.8f, 0), vec3(0.4f, 0, 0)},
        {"beyond the edge, 6 deg", vec3(1.9f, -0.6f, 20), vec3(0, 1.2f, 0), vec3(0.8f, 0, 0)},
        {"behind the plate, -3 deg", vec3(-1.3f, -0.4f, 20), vec3(0, 0.8f, 0), vec3(0.5f, 0, 0)},
    };
    const int samples = 20000;
    const double threshold = sidak_threshold(0.01, 3 * 3);
    for (const Placement& pl : placements) {
        test::SceneBuilder b;
        const int plate = b.material(make_lambert(Spectrum(0.3f)));
        b.set_diffraction(plate);
        b.box_solid(vec3(-4, -4, -0.01f), vec3(0, 4, 0), plate);
        const int emitter = b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f));
        b.quad(pl.corner, pl.u, pl.v, emitter);
        b.data().defaults.diffraction.wavelength_m = kRadioWavelength;
        const auto scene = b.build();
        const DiffractionConfig config = resolve_diffraction(scene->data().defaults.diffraction);
        RunningStats stats[3];
        const Strategy strategies[3] = {Strategy::Mis, Strategy::LightOnly, Strategy::BsdfOnly};
        for (int k = 0; k < 3; ++k) {
            IntegratorSettings settings;
            settings.max_depth = 1;
            settings.strategy = strategies[k];
            settings.diffraction = &config;
            RayCounters rays;
            DiffractionCounters dc;
            for (int i = 0; i < samples; ++i) {
                Rng rng = Rng::for_sample(5 + k, 0, static_cast<std::uint64_t>(i));
                stats[k].add(
                    static_cast<double>(trace_path(scene->data(), settings, vec3(-0.2f, 0.1f, -30),
                                                   vec3(0, 0, 1), rng, rays, &dc)
                                            .y));
            }
            CHECK(dc.lobes == static_cast<std::uint64_t>(samples));
        }
        const char* names[3] = {"MIS", "NEE", "lobe sampling"};
        for (int a = 0; a < 3; ++a)
            for (int c = a + 1; c < 3; ++c) {
                const TTestResult t = welch_t_test(stats[a], stats[c]);
                INFO(pl.name << ": " << names[a] << " " << stats[a].mean() << " +- "
                             << stats[a].std_error() << ", " << names[c] << " " << stats[c].mean()
                             << " +- " << stats[c].std_error() << ", p = " << t.p_value);
                CHECK(t.p_value > threshold);
            }
        // Power. MIS and NEE see the light to 8 % or better. Lobe sampling alone is
        // weak away from the lobe's core (measured 6 % at 1.5 deg, 20 % at
        // -3 deg, 38 % at 6 deg with 20000 samples: docs/DIFFRACTION.md);
        // its mean is still in the t-tests.
        // 8 % resolves a 25 % bias at 3 standard errors.
        for (int k = 0; k < 2; ++k) {
            CHECK(stats[k].mean() > 0.0);
            CHECK(stats[k].std_error() < 0.08 * stats[k].mean());
        }
        CHECK(stats[2].mean() > 0.0);
        // MIS is never much worse than the better of the two.
        CHECK(stats[0].std_error() < 1.5 * std::min(stats[1].std_error(), stats[2].std_error()));
    }
}

TEST_CASE(
    "diffraction: a lobe's next-event estimation with one light sample or several, the "
    "same light",
    "[stat][render][diffraction]") {
    // The one-vertex set-up above, lit through the lobe by a point light
    // (exit points aimed at it, a fresh one per sample) or by an emitter
    // (MIS against the lobe's continuation): n light samples with 1/n of
    // the weight each (one per edge piece here, IntegratorSettings::
    // lobe_pieces_per_light_sample = 1: the lobe has 12 pieces, so 8) keep the
    // mean (Welch t-test per light), and for the point light they are n
    // draws, not one: the standard error at equal paths falls (without the
    // 1/n the means differ n-fold; with one exit point reused for all, the
    // error does not fall).
    const int paths = 20000;
    const double threshold = sidak_threshold(0.01, 2);
    for (const bool area : {false, true}) {
        test::SceneBuilder b;
        const int plate = b.material(make_lambert(Spectrum(0.3f)));
        b.set_diffraction(plate);
        b.box_solid(vec3(-4, -4, -0.01f), vec3(0, 4, 0), plate);
        if (area)
            b.quad(vec3(1.9f, -0.6f, 20), vec3(0, 1.2f, 0), vec3(0.8f, 0, 0),
                   b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f)));
        else
            b.point_light(vec3(1.0f, 0.1f, 20), Spectrum(1.0f));
        b.data().defaults.diffraction.wavelength_m = kRadioWavelength;
        const auto scene = b.build();
        const DiffractionConfig config = resolve_diffraction(scene->data().defaults.diffraction);
        RunningStats stats[2];
        DiffractionCounters dc[2];
        for (int k = 0; k < 2; ++k) {
            IntegratorSettings settings;
            settings.max_depth = 1;
            settings.diffraction = &config;
            settings.lobe_pieces_per_light_sample = k;  // 0: one sample; 1: one per piece
            RayCounters rays;
            for (int i = 0; i < paths; ++i) {
                Rng rng = Rng::for_sample(11 + k, 0, static_cast<std::uint64_t>(i));
                stats[k].add(
                    static_cast<double>(trace_path(scene->data(), settings, vec3(-0.2f, 0.1f, -30),
                                                   vec3(0, 0, 1), rng, rays, &dc[k])
                                            .y));
            }
        }
        const TTestResult t = welch_t_test(stats[0], stats[1]);
        INFO((area ? "emitter" : "point light")
             << ": one sample " << stats[0].mean() << " +- " << stats[0].std_error()
             << ", one per piece " << stats[1].mean() << " +- " << stats[1].std_error()
             << ", p = " << t.p_value << "; pieces per lobe "
             << static_cast<double>(dc[1].edges) / static_cast<double>(dc[1].lobes));
        CHECK(dc[1].edges >= 4 * dc[1].lobes);
        CHECK(stats[0].mean() > 0.0);
        CHECK(stats[0].std_error() < 0.05 * stats[0].mean());
        CHECK(t.p_value > threshold);
        if (!area)
            CHECK(stats[1].std_error() < 0.8 * stats[0].std_error());
    }
}

namespace {

// The long wall's lit front face near its top edge, seen by an orthographic
// camera in front of it (rows 0-3 above the edge, rows 4-15 the face from
// 0 to 3 m below it, all within R_f of it), every hit building a lobe: a
// wide emitter behind the camera lights the face (normal +z), a 4 m one
// behind the wall faces it (normal -z) and the face's lobes reach it over
// the edge.
std::shared_ptr<Scene> lit_face_view() {
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.8f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(-30, 0, -0.5f), vec3(30, 10, 0.5f), wall);
    const int emitter = b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f));
    b.quad(vec3(-60, -10, -20), vec3(120, 0, 0), vec3(0, 40, 0), emitter);
    b.quad(vec3(-2, 10, 20), vec3(0, 4, 0), vec3(4, 0, 0), emitter);
    b.orthographic_camera(vec3(0, 9, -10), vec3(0, 0, 1), vec3(0, 1, 0), 4.0f);
    b.data().defaults.diffraction.wavelength_m = kRadioWavelength;
    return b.build();
}

// `a` against `b` per band of 4 rows of the face (rows 4-15), paired per
// pixel (the face darkens towards the edge): a t-test per band, and the
// power to see a 10 % bias at four standard errors.
void check_bands_agree(const Image& a, const Image& b, const char* what) {
    const int bands = 3, rows = 4;
    const double threshold = sidak_threshold(0.01, bands);
    for (int band = 0; band < bands; ++band) {
        const int y0 = 4 + band * rows;
        const RunningStats level = test::region_stats(a, 0, y0, 16, y0 + rows, 0);
        RunningStats diff;
        for (int y = y0; y < y0 + rows; ++y)
            for (int x = 0; x < 16; ++x)
                diff.add(static_cast<double>(a.at(x, y, 0)) - static_cast<double>(b.at(x, y, 0)));
        const TTestResult t = t_test(diff, 0.0);
        INFO("rows " << y0 << "-" << y0 + rows - 1 << ": both parts' light " << level.mean() << ", "
                     << what << " differs by " << diff.mean() << " +- " << diff.std_error()
                     << " (p = " << t.p_value << ")");
        CHECK(level.mean() > 0.0);
        CHECK(t.p_value > threshold);
        CHECK(diff.std_error() < 0.025 * level.mean());
    }
}

}  // namespace

TEST_CASE("diffraction: a lit face near its edge, both parts' light against lobe and BSDF sampling",
          "[stat][render][diffraction]") {
    // The path tracer estimates the light of both parts (the lobe's and the
    // shader's) at every vertex with a lobe, whichever continues
    // (docs/ALGORITHM.md section 6, "Both parts' light"). Its mean must be
    // what BSDF and lobe sampling alone find (no light sampling at all).
    // The shader's light taken with (1 - D) / (1 - P), as a branch of its
    // own would, fails by 8-130 standard errors. The lobe's light taken
    // with 1 / P is not seen here: towards these area lights the lobe's
    // continuations carry nearly all of its light (MIS).
    const auto render_with = [](const Scene& scene, Strategy strategy, std::uint64_t seed) {
        RenderSettings s;
        s.width = 16;
        s.height = 16;
        s.spp = 1024;
        s.max_depth = 1;
        s.strategy = strategy;
        s.seed = seed;
        return render(scene, s);
    };
    const auto areas = lit_face_view();
    check_bands_agree(render_with(*areas, Strategy::Mis, 1),
                      render_with(*areas, Strategy::BsdfOnly, 2), "lobe and BSDF sampling");
}

TEST_CASE("radio: MIS and lobe sampling agree per region behind a long wall",
          "[stat][render][diffraction]") {
    // A 60 m wall 10 m high, a 60 m x 4 m emitter 20 m in front of it that
    // the plane behind it cannot see: all its light there is diffracted over
    // the wall's top edge. NEE alone is heavy-tailed here (the lobe is about
    // 1 / (k sigma) = 0.006 rad wide along the edge, a small target for area
    // sampling of a 60 m emitter: docs/DIFFRACTION.md), so the render-level
    // check is MIS against lobe and BSDF sampling only; the vertex-level
    // test above covers NEE. Paired per cell as in strategies_test.
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.2f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(-30, 0, -0.5f), vec3(30, 10, 0.5f), wall);
    const int emitter = b.material(make_lambert(Spectrum(0.0f)), Spectrum(1.0f));
    b.quad(vec3(-30, 2, -20), vec3(60, 0, 0), vec3(0, 4, 0), emitter);  // normal +z
    const int cells = 8, rows = 2;  // regions: pairs of rows (the wall is long in x)
    b.irradiance_plane("map", {0, 1.5, 12}, {0, 1, 0}, {0, 0, -1}, {20, 20}, {cells, cells});
    b.data().defaults.diffraction.wavelength_m = kRadioWavelength;
    const auto scene = b.build();
    auto render_with = [&](Strategy strategy, std::uint64_t seed, bool diffraction) {
        RenderSettings s;
        s.irradiance_plane = "map";
        s.spp = 2048;
        s.max_depth = 2;
        s.strategy = strategy;
        s.seed = seed;
        s.no_diffraction = !diffraction;
        return render(*scene, s);
    };
    const Image mis = render_with(Strategy::Mis, 1, true);
    const Image sampled = render_with(Strategy::BsdfOnly, 2, true);
    const Image plain = render_with(Strategy::Mis, 3, false);
    const int regions = cells / rows;
    const double threshold = sidak_threshold(0.01, regions);
    for (int ry = 0; ry < regions; ++ry) {
        const int y0 = ry * rows;
        const RunningStats level = test::region_stats(mis, 0, y0, cells, y0 + rows, 0);
        RunningStats diff;
        for (int y = y0; y < y0 + rows; ++y)
            for (int x = 0; x < cells; ++x) {
                diff.add(static_cast<double>(mis.at(x, y, 0)) -
                         static_cast<double>(sampled.at(x, y, 0)));
                CHECK(plain.at(x, y, 0) == 0.0f);  // the geometric shadow
            }
        const TTestResult t = t_test(diff, 0.0);
        INFO("rows " << y0 << "-" << y0 + rows - 1 << ": MIS mean " << level.mean()
                     << ", lobe sampling differs by " << diff.mean() << " +- " << diff.std_error()
                     << ", p = " << t.p_value);
        CHECK(t.p_value > threshold);
        CHECK(level.mean() > 0.0);
        // Power: a 60 % bias (double counting would be 100 %) is 3 errors.
        CHECK(diff.std_error() < 0.2 * level.mean());
    }
}

namespace {

// An orthographic camera straight above the front roof edge of a black
// diffracting building (test::add_black_building) on a grey ground lit by a
// point light in front of it: the image's lower half (rows 8-15) is the roof
// (z in [-5, -1]), which glows only through its lobes, with the light (the
// lobe's next-event estimation) and with the lit ground below the edge (its
// continuations and its lit points); rows 0-7 are the lit ground. With
// `spot`, a spot light beside it lights the ground below the edge too.
std::shared_ptr<Scene> roof_edge_view(bool spot = false) {
    test::SceneBuilder b;
    test::add_black_building(b);
    b.quad(vec3(-60, 0, -60), vec3(0, 0, 120), vec3(120, 0, 0),
           b.material(make_lambert(Spectrum(0.5f))));
    b.orthographic_camera(vec3(0, 30, -5), vec3(0, -1, 0), vec3(0, 0, -1), 4.0f);
    b.point_light(vec3(0, 5, -40), Spectrum(1000.0f));
    if (spot)
        b.data().lights.push_back(make_spot_light(
            vec3(12, 8, -30), glm::normalize(vec3(-12, -8, 22)), Spectrum(3000.0f), 0.2f, 0.4f));
    b.data().defaults.diffraction.wavelength_m = 1.0;
    b.data().defaults.diffraction.sigma_wavelengths = 1.0;
    b.data().defaults.diffraction.far_field_wavelengths = 2.0;  // the roof is 15 m away
    return b.build();
}

// 16 x 16 at 256 spp; max depth 4, so that Russian roulette runs (from the
// third event), comparing a split path with its share.
RenderSettings roof_edge_settings(std::uint64_t seed, int splits, int lit_points) {
    RenderSettings s;
    s.width = 16;
    s.height = 16;
    s.spp = 256;
    s.max_depth = 4;
    s.seed = seed;
    s.camera_lobe_splits = splits;
    s.camera_lobe_lit_points = lit_points;
    return s;
}

double row_mean(const Image& image, int y0, int y1) {
    double sum = 0.0;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < image.width; ++x)
            sum += static_cast<double>(image.at(x, y, 0));
    return sum / (image.width * (y1 - y0));
}

// The roof's mean (rows 8-15) over 8 renders from seeds seed0, seed0 + 1, ...
RunningStats roof_means(const Scene& scene, int splits, int lit_points, std::uint64_t seed0) {
    RunningStats roof;
    for (std::uint64_t k = 0; k < 8; ++k)
        roof.add(row_mean(render(scene, roof_edge_settings(seed0 + k, splits, lit_points)), 8, 16));
    return roof;
}

}  // namespace

TEST_CASE("diffraction: a camera's first lobe split in n directions keeps its mean",
          "[stat][render][diffraction]") {
    // Split in 4 directions (RenderSettings::camera_lobe_splits, each with
    // 1/4 of the throughput) the roof's mean must be the same as with one.
    // (Without the 1/4 the continuations' part is 4 times higher.) No lit
    // points: the splitting alone.
    const auto scene = roof_edge_view();
    RenderSettings plain_settings = roof_edge_settings(1, 1, 0);
    plain_settings.spp = 4;
    plain_settings.no_diffraction = true;
    const Image plain = render(*scene, plain_settings);
    REQUIRE(row_mean(plain, 8, 16) == 0.0);
    REQUIRE(row_mean(plain, 0, 8) > 0.0);
    // The same image for any thread count (the splits are traced in order,
    // from the sample's own random numbers).
    RenderSettings one_thread = roof_edge_settings(7, 4, 0), three_threads = one_thread;
    one_thread.spp = three_threads.spp = 16;
    one_thread.threads = 1;
    three_threads.threads = 3;
    const Image a = render(*scene, one_thread), c = render(*scene, three_threads);
    CHECK(a.pixels == c.pixels);
    const RunningStats one = roof_means(*scene, 1, 0, 1), four = roof_means(*scene, 4, 0, 101);
    const TTestResult t = welch_t_test(four, one);
    INFO("roof: one direction " << one.mean() << " +- " << one.std_error() << ", four "
                                << four.mean() << " +- " << four.std_error()
                                << " (p = " << t.p_value << ")");
    CHECK(one.mean() > 0.0);
    CHECK(t.p_value > 0.01);
    // Power: a 25 % bias is four standard errors of the difference.
    CHECK(std::hypot(one.std_error(), four.std_error()) < 0.06 * one.mean());
}

TEST_CASE("diffraction: a camera's first lobe connected to lit points keeps its mean",
          "[stat][render][diffraction]") {
    // The roof's lobes also connect to points where the light's rays meet
    // the ground (RenderSettings::camera_lobe_lit_points), shared by the
    // power heuristic with the continuations' light samples there: the
    // roof's mean must be the same without them as with 1 and 4 of them and
    // 4 directions, and 1 and 4 of them and 1 direction (the MIS counts),
    // and with a spot light beside the point light (two lights to choose
    // from, a cone). Counting the shared paths twice (the continuations'
    // light samples unweighted) is 15-17 % high (p < 1e-7). Measured once:
    // the lit points take the roof's standard error from 4.7e-5 to
    // 0.9e-5-1.0e-5 at equal samples.
    const auto scene = roof_edge_view();
    // The same image for any thread count.
    RenderSettings one_thread = roof_edge_settings(7, 4, 1), three_threads = one_thread;
    one_thread.spp = three_threads.spp = 16;
    one_thread.threads = 1;
    three_threads.threads = 3;
    CHECK(render(*scene, one_thread).pixels == render(*scene, three_threads).pixels);
    const auto with_spot = roof_edge_view(true);
    const RunningStats none = roof_means(*scene, 4, 0, 1);
    const RunningStats spot_none = roof_means(*with_spot, 4, 0, 401);
    const double threshold = sidak_threshold(0.01, 5);
    struct Case {
        bool spot;
        int splits, lit_points;
        std::uint64_t seed0;
    };
    for (const Case& c : {Case{false, 4, 1, 101}, Case{false, 4, 4, 201}, Case{false, 1, 1, 301},
                          Case{false, 1, 4, 501}, Case{true, 4, 4, 601}}) {
        const RunningStats& base = c.spot ? spot_none : none;
        const RunningStats lit =
            roof_means(c.spot ? *with_spot : *scene, c.splits, c.lit_points, c.seed0);
        const TTestResult t = welch_t_test(lit, base);
        INFO((c.spot ? "with the spot, " : "")
             << "roof: no lit points " << base.mean() << " +- " << base.std_error() << "; "
             << c.lit_points << " with " << c.splits << " directions " << lit.mean() << " +- "
             << lit.std_error() << " (p = " << t.p_value << ")");
        CHECK(base.mean() > 0.0);
        CHECK(t.p_value > threshold);
        // Power: a 10 % bias is four standard errors of the difference.
        CHECK(std::hypot(base.std_error(), lit.std_error()) < 0.025 * base.mean());
    }
}
