// The scene report through the public API (include/fsdiff/inspect.h): its
// numbers for scenes/cornell_box.gltf (no diffraction) and
// scenes/radio_building.gltf (a diffracting box, README.md's example), and
// its renderings against what `fsdiff inspect` prints and writes.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fsdiff/inspect.h"
#include "fsdiff/scene.h"
#include "fsdiff/units.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;
using namespace fsdiff::test;

namespace {

std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The report's text and JSON are what the CLI prints and writes for the
// same scene name.
void check_cli_agrees(const SceneReport& report, const std::string& path, const std::string& dir) {
    const std::string json = dir + "/report.json";
    const CliResult r = run_cli({"inspect", path, "--json", json});
    REQUIRE(r.exit_code == 0);
    std::string warnings;
    for (const std::string& w : report.warnings)
        warnings += "warning: " + w + "\n";
    CHECK(r.output == warnings + scene_report_text(report));
    CHECK(read_file(json) == scene_report_json(report));
}

}  // namespace

TEST_CASE("inspect api: the Cornell box has no diffraction", "[inspect][cli]") {
    const std::string path = source_path("scenes/cornell_box.gltf");
    const SceneReport r = inspect_scene(*load_scene(path), path);
    CHECK(r.scene == path);
    CHECK(r.summary.meshes == 7);
    CHECK(r.summary.triangles == 6 + 3 * 2 + 2 * 12 + 320);
    CHECK(r.materials == 6);
    // Edge counts derived in inspect_cli_test.cpp from scenes/README.md.
    CHECK(r.edges.welded_vertices == 8 + 3 * 4 + 2 * 8 + 162);
    CHECK(r.edges.edges == 13 + 3 * 5 + 2 * 18 + 480);
    CHECK(r.edges.boundary == 8 + 3 * 4);
    CHECK(r.edges.feature == 2 + 2 * 12 + 480);
    CHECK(r.edges.non_manifold == 0);
    REQUIRE(r.cameras.size() == 1);
    CHECK(r.cameras[0].name == "camera");
    CHECK_FALSE(r.cameras[0].is_default);
    CHECK(r.cameras[0].width == 512);
    CHECK(r.cameras[0].height == 512);
    CHECK(r.cameras[0].pixel == Approx(0.69 / 512));
    CHECK(r.cameras[0].origin_m[2] == Approx(1.94));
    CHECK(r.planes.empty());
    CHECK_FALSE(r.diffraction.enabled);
    CHECK(r.diffraction.reason == "no material has extras.fsdiff.diffraction");
    CHECK(r.diffraction.sensors.empty());
    CHECK(std::isnan(r.diffraction.lobe.e_median_m));
    check_cli_agrees(r, path, temp_dir("inspect_api_cornell"));
}

TEST_CASE("inspect api: the diffracting building of README.md", "[inspect][cli]") {
    const std::string path = source_path("scenes/radio_building.gltf");
    const SceneReport r = inspect_scene(*load_scene(path), path);
    const DiffractionReport& d = r.diffraction;
    REQUIRE(d.enabled);
    CHECK(d.reason == "1 material, 1 mesh, 12 triangles");
    CHECK(d.materials == std::vector<std::string>{"concrete"});
    const double lambda = wavelength_of_frequency(3.5e9);
    CHECK(d.wavelength_m == lambda);
    CHECK(d.wavelength_from_scene);
    CHECK(d.sigma_m == Approx(25 * lambda));
    CHECK(d.footprint_sigmas == 3);
    CHECK(d.footprint_radius_m == Approx(75 * lambda));
    REQUIRE(d.meshes.size() == 1);
    CHECK(d.meshes[0].name == "building/0");
    CHECK(d.meshes[0].edges.feature == 12);
    // A 20 x 15 x 10 m box: its 12 sides are the candidates.
    CHECK(d.lobe.candidate_edges == 12);
    CHECK(d.lobe.e_min_m == Approx(10));
    CHECK(d.lobe.e_median_m == Approx(15));
    CHECK(d.lobe.e_max_m == Approx(20));
    CHECK(d.lobe.max_effective_m == Approx(150 * lambda));
    CHECK(d.lobe.width_median_rad == Approx(0.65 * lambda / (150 * lambda)));
    CHECK(d.lobe.width_shortest_rad == Approx(0.65 * lambda / 10));
    CHECK(d.center_m == std::array<double, 3>{0, 7.5, 0});
    REQUIRE(d.sensors.size() == 2);
    CHECK(d.sensors[0].kind == "camera");
    CHECK(d.sensors[0].resolution_rad == Approx(0.7 / 480));
    CHECK(d.sensors[1].kind == "irradiance plane");
    CHECK(d.sensors[1].element_m == Approx(0.625));
    CHECK(d.sensors[1].resolution_rad == Approx(0.625 / d.sensors[1].distance_m));
    CHECK(d.sensors[1].distance_m == Approx(20.88).margin(0.005));
    CHECK(r.warnings.empty());

    // The lines README.md shows.
    const std::string text = scene_report_text(r);
    CHECK(text.find("\nfootprint radius R_f: 6.424 m (3 sigma)\n") != std::string::npos);
    CHECK(text.find("\ncandidate edge length: shortest 10 m, median 15 m, longest 20 m\n") !=
          std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(scene_report_json(r));
    CHECK(j["diffraction"]["candidate_edges"] == 12);
    CHECK(j["diffraction"]["sensors"][1]["visible"] == false);
    check_cli_agrees(r, path, temp_dir("inspect_api_building"));
}

TEST_CASE("inspect api: the procedural city has what a city benchmark needs", "[inspect][cli]") {
    // scenes/city.gltf, written by tools/make_city.py --seed 1 (scenes/README.md).
    const std::string path = source_path("scenes/city.gltf");
    const SceneReport r = inspect_scene(*load_scene(path), path);
    CHECK(r.summary.triangles >= 150000);
    CHECK(r.summary.degenerate_skipped == 0);
    CHECK(r.summary.point_lights == 1);
    REQUIRE(r.cameras.size() == 1);
    CHECK(r.cameras[0].width == 250);
    CHECK(r.cameras[0].height == 167);
    REQUIRE(r.planes.size() == 1);
    CHECK(r.planes[0].name == "map");
    // The defects of real exports, on purpose: open meshes (awnings, a
    // billboard) and non-manifold edges (touching solids, joined houses).
    CHECK(r.edges.boundary > 0);
    CHECK(r.edges.non_manifold > 0);
    // Everything diffracts but the ground.
    const DiffractionReport& d = r.diffraction;
    REQUIRE(d.enabled);
    CHECK(d.materials == std::vector<std::string>{"concrete"});
    CHECK(d.wavelength_m == 0.1);
    CHECK(r.summary.diffracting_meshes + 1 == r.summary.meshes);
    CHECK(r.summary.diffracting_triangles + 2 == r.summary.triangles);
    CHECK(r.warnings.empty());
}
