// The pattern of one beam through the public API (include/fsdiff/pattern.h),
// against a lobe built here from a brute-force gather of the footprint, and
// against what `fsdiff pattern` writes for the same beam.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "diffraction/lobe.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/pattern.h"
#include "fsdiff/scene.h"
#include "fsdiff/units.h"
#include "geometry/edge_adjacency.h"
#include "geometry/footprint_query.h"
#include "geometry/triangle_distance.h"
#include "render/scene_data.h"
#include "tests/support/cli_runner.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;
using namespace fsdiff::test;

namespace {

// The README's example: 300 GHz, straight down about 1 cm inside a top
// corner of the Cornell box's short box.
PatternBeam readme_beam() {
    PatternBeam beam;
    beam.point_m = {0.26, 0.3, 0.38};
    beam.direction = {0, -1, 0};
    beam.wavelength_m = wavelength_of_frequency(300e9);
    beam.sigma_m = 25 * beam.wavelength_m;
    return beam;
}

glm::dvec3 d3(const std::array<double, 3>& v) {
    return {v[0], v[1], v[2]};
}

// The lobe from every triangle of every mesh within R_f of the capsule's
// axis, found by testing each one, mesh by mesh: what the pattern must
// reproduce to the last bit. Edges that rest on another surface are passed
// as the query passes them (geometry/resting_edges.h; tested on their own
// in resting_edges_test.cpp).
diffraction::Lobe brute_force_lobe(const Scene& scene, const PatternBeam& b,
                                   std::size_t& triangles) {
    const detail::SceneData& data = scene.data();
    diffraction::Beam beam;
    beam.p = d3(b.point_m);
    beam.d = d3(b.direction);
    beam.wavelength_m = b.wavelength_m;
    beam.sigma_m = b.sigma_m;
    const double radius = 3 * b.sigma_m, half = kFootprintDepthRadii * radius;
    const glm::dvec3 s0 = beam.p - half * beam.d, s1 = beam.p + half * beam.d;
    std::vector<diffraction::FootprintTriangle> footprint;
    const FootprintQuery query(data.bvh, data.meshes, std::vector<bool>(data.meshes.size(), true));
    for (unsigned m = 0; m < data.meshes.size(); ++m) {
        const Mesh& mesh = data.meshes[m];
        const EdgeAdjacency adjacency = build_edge_adjacency(mesh);
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const auto v = [&](int i) {
                const vec3 p = mesh.positions[mesh.triangles[t][i]];
                return glm::dvec3(p.x, p.y, p.z);
            };
            if (!(squared_distance_segment_triangle(s0, s1, v(0), v(1), v(2)) <= radius * radius))
                continue;
            diffraction::FootprintTriangle ft = footprint_triangle(mesh, adjacency, t);
            for (int i = 0; i < 3; ++i)
                if ((query.resting_edges(m, static_cast<unsigned>(t)) >> i) & 1u)
                    ft.neighbour_normal[i] = glm::dvec3(mesh.area_normal(t));
            footprint.push_back(ft);
        }
    }
    triangles = footprint.size();
    return diffraction::Lobe(diffraction::build_aperture(footprint, beam));
}

// The pattern's numbers are exactly those of the brute-force lobe.
void check_against_brute_force(const Scene& scene, const PatternBeam& beam) {
    const Pattern pattern(scene, beam);
    std::size_t triangles = 0;
    const diffraction::Lobe lobe = brute_force_lobe(scene, beam, triangles);
    CHECK(pattern.footprint_triangles() == triangles);
    CHECK(pattern.empty() == lobe.empty());
    CHECK(pattern.intercepted_power() == lobe.intercepted_power());
    CHECK(pattern.diffracted_ratio() == lobe.diffracted_ratio());
    CHECK(pattern.quality() == lobe.quality());
    const std::vector<PatternEdge> edges = pattern.edges();
    REQUIRE(edges.size() == lobe.aperture().edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const diffraction::EdgePiece& e = lobe.aperture().edges[i];
        CHECK(edges[i].v_m == std::array<double, 2>{e.v.x, e.v.y});
        CHECK(edges[i].e_m == std::array<double, 2>{e.e.x, e.e.y});
        CHECK(edges[i].a == e.a);
        CHECK(edges[i].z_m == e.z);
    }
    for (const std::array<double, 2> xi : {std::array<double, 2>{0.01, -0.02}, {0.1, 0.05}})
        CHECK(pattern.eval(xi) == lobe.eval({xi[0], xi[1]}));
}

}  // namespace

TEST_CASE("pattern api: the README's beam, as `fsdiff pattern` writes it", "[pattern][cli]") {
    const std::string scene_path = source_path("scenes/cornell_box.gltf");
    const std::shared_ptr<Scene> scene = load_scene(scene_path);
    const Pattern pattern(*scene, readme_beam());
    // README.md: the box intercepts P_A = 0.38, D = 0.82, int g = 0.51,
    // from the two top edges meeting at the corner, in 10 pieces.
    CHECK(pattern.intercepted_power() == Approx(0.3829).margin(5e-5));
    CHECK(pattern.diffracted_ratio() == Approx(0.821).margin(5e-4));
    CHECK(pattern.edges().size() == 10);
    CHECK(pattern.footprint_radius_m() == Approx(75 * readme_beam().wavelength_m));
    CHECK(pattern.k_rad_per_m() == Approx(2 * 3.14159265358979 / readme_beam().wavelength_m));
    const std::array<double, 3> d = pattern.d();
    CHECK(d == std::array<double, 3>{0, -1, 0});

    const std::string dir = temp_dir("pattern_api_readme");
    const int res = 16;
    const CliResult r = run_cli({"pattern", scene_path, "--point", "0.26,0.3,0.38", "--dir",
                                 "0,-1,0", "--frequency", "300e9", "--res", std::to_string(res),
                                 "-o", dir + "/lobe.exr", "--json", dir + "/lobe.json", "-q"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream in(dir + "/lobe.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    CHECK(j["D"].get<double>() == pattern.diffracted_ratio());
    CHECK(j["P_A"].get<double>() == pattern.intercepted_power());
    CHECK(j["edge_count"].get<std::size_t>() == pattern.edges().size());
    CHECK(j["footprint_triangles"].get<std::size_t>() == pattern.footprint_triangles());
    const DiskIntegral integral = pattern.integrate_over_disk();
    CHECK(j["integral_g"].get<double>() == integral.value);
    CHECK(integral.value == Approx(0.51).margin(0.005));

    // The EXR holds the API's image, pixel for pixel, and its metadata.
    const double extent = default_pattern_extent(25);
    CHECK(extent == 0.2);
    const Image written = read_image(dir + "/lobe.exr");
    const Image image = pattern.image(extent, res, scene_path);
    REQUIRE(written.pixels.size() == image.pixels.size());
    CHECK(written.pixels == image.pixels);
    double total = 0;
    for (int jj = 0; jj < res; ++jj)
        for (int i = 0; i < res; ++i) {
            const float want =
                static_cast<float>(pattern.eval(pattern_pixel_xi(i, jj, extent, res)));
            CHECK(image.at(i, jj, 0) == want);
            total += static_cast<double>(want);
        }
    CHECK(total > 0);
    // Every attribute of the API's image is in the file (with OpenEXR's own).
    const auto holds = [](const Image& im, const std::string& key, const std::string& value) {
        return std::count(im.metadata.begin(), im.metadata.end(), std::pair(key, value)) == 1;
    };
    for (const auto& [key, value] : image.metadata)
        CHECK(holds(written, key, value));
    CHECK(holds(image, "fsdiff:scene", scene_path));
    CHECK(holds(image, "fsdiff:dir", "0,-1,0"));
    char d_text[32];  // D to all digits
    std::snprintf(d_text, sizeof d_text, "%.17g", pattern.diffracted_ratio());
    CHECK(holds(image, "fsdiff:D", d_text));
}

TEST_CASE("pattern api: the exact distance of the footprint test", "[pattern]") {
    // Distance to a triangle against a dense barycentric sampling of it.
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0.2, 1, 0.3);
    for (const glm::dvec3 p :
         {glm::dvec3(0.3, 0.3, 0.5), glm::dvec3(-1, -1, 0), glm::dvec3(2, 0.1, 0),
          glm::dvec3(0.5, -0.5, 0.1), glm::dvec3(0.1, 2, -1), glm::dvec3(0.3, 0.2, 0.0)}) {
        double best = 1e300;
        const int n = 400;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const glm::dvec3 q = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
                best = std::min(best, glm::dot(p - q, p - q));
            }
        const double exact = fsdiff::squared_distance_to_triangle(p, a, b, c);
        CHECK(exact <= best + 1e-15);
        CHECK(std::sqrt(best) - std::sqrt(exact) < 4e-3);  // the sampling's spacing
    }
}

TEST_CASE("pattern api: the footprint is the brute-force gather's, in its order", "[pattern]") {
    const std::shared_ptr<Scene> box = load_scene(source_path("scenes/cornell_box.gltf"));
    PatternBeam beam = readme_beam();
    check_against_brute_force(*box, beam);
    // Along the short box's top edge, obliquely, through a wall corner, and
    // at a lower frequency whose footprint holds many meshes.
    beam.point_m = {0.32, 0.3, 0.1};
    beam.direction = {0.6, -0.8, 0};
    check_against_brute_force(*box, beam);
    beam.point_m = {0.5, 0.0, -0.5};
    beam.direction = {-0.48, 0.6, 0.64};
    check_against_brute_force(*box, beam);
    beam.wavelength_m = 4e-3;
    beam.sigma_m = 25 * beam.wavelength_m;
    beam.point_m = {0.0, 0.3, 0.0};
    check_against_brute_force(*box, beam);

    // The quad of valid_small (y = 0, x and z in [-1, 1], its diagonal from
    // (1, 0, -1) to (-1, 0, 1)), beams straight down.
    const std::shared_ptr<Scene> quad = load_scene(source_path("tests/inputs/valid_small.gltf"));
    const auto triangles = [&](std::array<double, 3> p, double footprint_radius) {
        PatternBeam b;
        b.point_m = p;
        b.direction = {0, -1, 0};
        b.sigma_m = footprint_radius / 3;
        b.wavelength_m = b.sigma_m / 25;
        check_against_brute_force(*quad, b);
        return Pattern(*quad, b).footprint_triangles();
    };
    // At the middle of the edge x = 1: only the triangle holding it, until
    // R_f reaches the diagonal 1/sqrt(2) m away.
    CHECK(triangles({1, 0, 0}, 0.075) == 1);
    CHECK(triangles({1, 0, 0}, 0.7071) == 1);
    CHECK(triangles({1, 0, 0}, 0.7072) == 2);
    // The capsule reaches 3 R_f = 0.225 m up- and downstream of the point:
    // at 0.2 m above the quad it holds the triangle (near the edge x = 1,
    // and 0.1 m from both edges, where no candidate edge is within R_f),
    // at 0.31 m (0.085 m beyond the capsule's end) nothing.
    CHECK(triangles({0.95, 0.2, 0.5}, 0.075) == 1);
    CHECK(triangles({0.9, 0.2, 0.9}, 0.075) == 1);
    CHECK(triangles({0.9, 0.31, 0.9}, 0.075) == 0);
}

TEST_CASE("pattern api: a plate whose edges lie between R_f and R_f + sigma still diffracts",
          "[pattern]") {
    // The footprint query finds no silhouette candidate within R_f = 75 mm
    // of the axis (the plate's edges are 90 mm away), but the aperture takes
    // edges out to R_f + sigma = 100 mm: the lobe is faint, not zero.
    SceneBuilder builder;
    const int white = builder.material(make_lambert(Spectrum(0.5f)));
    builder.quad({-0.09f, -0.09f, 0.0f}, {0.18f, 0.0f, 0.0f}, {0.0f, 0.18f, 0.0f}, white);
    const std::shared_ptr<Scene> plate = builder.build();
    PatternBeam beam;
    beam.point_m = {0, 0, 0};
    beam.direction = {0, 0, -1};
    beam.wavelength_m = 1e-3;
    beam.sigma_m = 25e-3;
    const Pattern pattern(*plate, beam);
    CHECK(pattern.footprint_triangles() == 2);
    CHECK_FALSE(pattern.empty());
    CHECK(pattern.intercepted_power() > 0.99);
    CHECK(pattern.diffracted_ratio() > 0.0);
    CHECK(pattern.diffracted_ratio() < 0.05);
    check_against_brute_force(*plate, beam);
    // Inside a wider plate nothing reaches the beam: a zero lobe, but the
    // triangles within the footprint are still counted.
    SceneBuilder wide;
    const int grey = wide.material(make_lambert(Spectrum(0.5f)));
    wide.quad({-0.5f, -0.5f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, grey);
    const Pattern inside(*wide.build(), beam);
    CHECK(inside.footprint_triangles() == 2);
    CHECK(inside.empty());
    CHECK(inside.diffracted_ratio() == 0.0);
    CHECK(inside.edges().empty());
    CHECK(inside.integrate_over_disk().value == 0.0);
}

TEST_CASE("pattern api: the sampler is seeded, and its weights average to int g", "[pattern]") {
    const std::shared_ptr<Scene> quad = load_scene(source_path("tests/inputs/valid_small.gltf"));
    PatternBeam beam;
    beam.point_m = {1, 0, 0};
    const double n = std::sqrt(0.3 * 0.3 + 1.0 + 0.5 * 0.5);
    beam.direction = {0.3 / n, -1 / n, 0.5 / n};
    beam.wavelength_m = 2e-2;
    beam.sigma_m = 25 * beam.wavelength_m;
    const Pattern pattern(*quad, beam);
    REQUIRE_FALSE(pattern.empty());
    PatternSampler a(pattern, 7), b(pattern, 7), c(pattern, 8);
    bool differs = false;
    double sum = 0, sum2 = 0;
    const int count = 20000;
    for (int i = 0; i < count; ++i) {
        const PatternSample s = a.next(), t = b.next(), u = c.next();
        CHECK(s.xi == t.xi);
        CHECK(s.weight == t.weight);
        differs = differs || s.xi != u.xi;
        if (s.xi[0] * s.xi[0] + s.xi[1] * s.xi[1] >= 1.0)
            CHECK(s.weight == 0.0);
        sum += s.weight;
        sum2 += s.weight * s.weight;
    }
    CHECK(differs);
    // 5 standard errors of the mean, plus twice the cubature's own error.
    const double mean = sum / count;
    const double se = std::sqrt((sum2 / count - mean * mean) / (count - 1));
    const DiskIntegral integral = pattern.integrate_over_disk();
    INFO("mean weight " << mean << " +- " << se << ", integral " << integral.value);
    CHECK(std::abs(mean - integral.value) <= 5 * se + 2 * integral.error_estimate);
    CHECK(se < 0.05 * integral.value);
    CHECK(integral.evaluations > 0);
    CHECK(integral.cells > 0);
}

TEST_CASE("pattern api: the JSON holds the pattern's numbers", "[pattern]") {
    const std::shared_ptr<Scene> box = load_scene(source_path("scenes/cornell_box.gltf"));
    const Pattern pattern(*box, readme_beam());
    PatternJsonInfo info;
    info.scene = "box";
    info.extent = 0.2;
    info.res = 8;
    info.peak_g = 12.5;
    info.preview_db_range = DbRange{-40, 10};
    const nlohmann::json j = nlohmann::json::parse(pattern.json(info));
    CHECK(j["scene"] == "box");
    CHECK(j["D"].get<double>() == pattern.diffracted_ratio());
    CHECK(j["Q"].get<double>() == pattern.quality());
    CHECK(j["psi0"][0].get<double>() == pattern.psi0().real());
    CHECK(j["frequency_hz"].get<double>() == Approx(300e9).epsilon(1e-12));
    CHECK(j["preview_db_range"] == nlohmann::json({-40.0, 10.0}));
    CHECK(j["peak_g"].get<double>() == 12.5);
    CHECK_FALSE(j.contains("integral_g"));  // not asked for
    REQUIRE(j["edges"].size() == pattern.edges().size());
    CHECK(j["edges"][0]["power"].get<double>() == *pattern.edges()[0].power);
    // A beam that the aperture's arithmetic cannot represent is refused.
    PatternBeam bad = readme_beam();
    bad.sigma_m = 0;
    CHECK_FALSE(beam_is_representable(bad.wavelength_m, bad.sigma_m));
    CHECK_THROWS_AS(Pattern(*box, bad), Error);
}

TEST_CASE("pattern api: bad arguments at its boundary are usage errors", "[pattern]") {
    const auto box = load_scene(source_path("scenes/cornell_box.gltf"));
    // A direction of length 2 would scale the capsule and the metadata.
    PatternBeam long_dir = readme_beam();
    long_dir.direction = {0, -2, 0};
    CHECK_THROWS_WITH(Pattern(*box, long_dir), Catch::Contains("unit beam direction"));
    long_dir.direction = *unit_direction(long_dir.direction);
    CHECK_NOTHROW(Pattern(*box, long_dir));

    Pattern pattern(*box, readme_beam());
    CHECK_THROWS_WITH(pattern.image(0.2, 0, "box"), Catch::Contains("res >= 1"));
    CHECK_THROWS_WITH(pattern.image(0.0, 8, "box"), Catch::Contains("extent in (0, 1]"));
    CHECK_THROWS_WITH(pattern.image(1.5, 8, "box"), Catch::Contains("extent in (0, 1]"));
    CHECK(pattern.image(1.0, 8, "box").pixels.size() == 64);

    // A sampler outlives a move of its pattern (it holds the lobe), and
    // refuses a pattern that was moved from.
    PatternSampler sampler(pattern, 5);
    const Pattern moved = std::move(pattern);
    PatternSampler again(moved, 5);
    CHECK(sampler.next().weight == again.next().weight);
    CHECK_THROWS_WITH(PatternSampler(pattern, 5), Catch::Contains("moved from"));
}
