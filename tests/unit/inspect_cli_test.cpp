// `fsdiff inspect` end to end (src/cli/inspect_command.cpp).
//
// Scenes: scenes/cornell_box.gltf (no diffraction; its edge counts are
// derived below from its geometry in scenes/README.md), and a 1 m box
// written here as glTF with an external buffer: 24 vertices (4 per face,
// as an exporter splits them), 12 triangles facing outwards, a diffracting
// material, f = 3.5 GHz, a perspective camera, a point light and a coarse
// irradiance plane.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fsdiff/units.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff::test;

namespace {

constexpr double kFrequency = 3.5e9;

// The first line of `output` that starts with `start`; empty when none does.
std::string line_starting(const std::string& output, const std::string& start) {
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);)
        if (line.rfind(start, 0) == 0)
            return line;
    return "";
}

// The text after "KEY: " on the line that starts with it.
std::string value_of(const std::string& output, const std::string& key) {
    const std::string line = line_starting(output, key + ": ");
    return line.empty() ? "" : line.substr(key.size() + 2);
}

long count(const std::string& output, const std::string& key) {
    const std::string v = value_of(output, key);
    REQUIRE(!v.empty());
    return std::stol(v);
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// The 1 m box [-0.5, 0.5]^3 as glTF; `scene_fsdiff` becomes scenes[0].extras.fsdiff.
std::string write_box_scene(const std::string& dir, const nlohmann::json& scene_fsdiff) {
    std::vector<float> positions;
    std::vector<std::uint16_t> indices;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {1, -1}) {
            std::array<float, 3> n{}, u{}, v{};
            n[axis] = 0.5f * static_cast<float>(sign);
            u[(axis + 1) % 3] = 0.5f;
            v[(axis + 2) % 3] = 0.5f;
            if (sign < 0)
                std::swap(u, v);  // keep u x v along the outward normal
            const auto base = static_cast<std::uint16_t>(positions.size() / 3);
            for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
                for (int k = 0; k < 3; ++k)
                    positions.push_back(n[k] + static_cast<float>(su) * u[k] +
                                        static_cast<float>(sv) * v[k]);
            for (int k : {0, 1, 2, 0, 2, 3})
                indices.push_back(static_cast<std::uint16_t>(base + k));
        }
    const std::size_t pos_bytes = positions.size() * sizeof(float);
    const std::size_t idx_bytes = indices.size() * sizeof(std::uint16_t);
    {
        std::ofstream bin(dir + "/box.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(positions.data()),
                  static_cast<std::streamsize>(pos_bytes));
        bin.write(reinterpret_cast<const char*>(indices.data()),
                  static_cast<std::streamsize>(idx_bytes));
    }
    const nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", {"KHR_lights_punctual"}},
        {"extensions",
         {{"KHR_lights_punctual",
           {{"lights", {{{"type", "point"}, {"intensity", 10.0}, {"name", "lamp"}}}}}}}},
        {"buffers", {{{"uri", "box.bin"}, {"byteLength", pos_bytes + idx_bytes}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pos_bytes}},
          {{"buffer", 0}, {"byteOffset", pos_bytes}, {"byteLength", idx_bytes}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", positions.size() / 3},
           {"type", "VEC3"},
           {"min", {-0.5, -0.5, -0.5}},
           {"max", {0.5, 0.5, 0.5}}},
          {{"bufferView", 1},
           {"componentType", 5123},
           {"count", indices.size()},
           {"type", "SCALAR"}}}},
        {"materials",
         {{{"name", "concrete"},
           {"pbrMetallicRoughness",
            {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}},
           {"extras", {{"fsdiff", {{"diffraction", true}}}}}}}},
        {"meshes",
         {{{"name", "box"},
           {"primitives",
            {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}}},
        {"cameras",
         {{{"name", "cam"},
           {"type", "perspective"},
           {"perspective", {{"yfov", 0.8}, {"aspectRatio", 4.0 / 3.0}, {"znear", 0.01}}}}}},
        {"nodes",
         {{{"name", "box"}, {"mesh", 0}},
          {{"name", "cam"}, {"camera", 0}, {"translation", {0.0, 0.0, 5.0}}},
          {{"name", "lamp"},
           {"translation", {0.0, 3.0, 3.0}},
           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1, 2}}, {"extras", {{"fsdiff", scene_fsdiff}}}}}},
    };
    const std::string path = dir + "/box.gltf";
    std::ofstream(path) << j.dump(2);
    return path;
}

// A 20 m plane of 4 x 4 cells 10 m from the box's centre: a cell subtends
// 5 m / 10 m = 0.5 rad, far more than the lobe.
const nlohmann::json kCoarsePlane = {
    {"name", "map"},         {"center", {0.0, 0.0, -10.0}}, {"normal", {0.0, 0.0, 1.0}},
    {"up", {0.0, 1.0, 0.0}}, {"size", {20.0, 20.0}},        {"cells", {4, 4}}};

}  // namespace

TEST_CASE("inspect: the Cornell box has no diffraction, and its edges add up", "[inspect][cli]") {
    const CliResult r = run_cli({"inspect", source_path("scenes/cornell_box.gltf")});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // From scenes/README.md. Meshes are glTF primitives: floor + ceiling +
    // back wall (one primitive, 4 vertices per quad), the red wall, the
    // green wall, the light quad, the two boxes (unwelded cubes, 24
    // vertices each) and the icosphere (subdivided twice: V 162, E 480,
    // F 320, all edges between non-coplanar faces).
    // - floor/ceiling/back: 12 vertices weld to 8 (the back wall shares its
    //   bottom edge with the floor and its top edge with the ceiling), 3 x 5
    //   - 2 = 13 edges, 8 on the boundary, the 2 shared ones feature edges;
    // - each single quad (2 walls, light): 4 vertices, 5 edges, 4 boundary;
    // - each box: 8 vertices, 18 edges (12 sides, feature; 6 diagonals).
    CHECK(count(r.output, "meshes") == 7);
    CHECK(count(r.output, "triangles") == 6 + 3 * 2 + 2 * 12 + 320);
    CHECK(count(r.output, "degenerate triangles skipped") == 0);
    CHECK(count(r.output, "welded vertices") == 8 + 3 * 4 + 2 * 8 + 162);
    CHECK(count(r.output, "edges") == 13 + 3 * 5 + 2 * 18 + 480);
    CHECK(count(r.output, "boundary edges") == 8 + 3 * 4);
    CHECK(count(r.output, "non-manifold edges") == 0);
    CHECK(count(r.output, "feature edges") == 2 + 2 * 12 + 480);
    CHECK(count(r.output, "inconsistent-winding edges") == 0);
    CHECK(count(r.output, "materials") == 6);
    CHECK(count(r.output, "point lights") == 0);
    CHECK(count(r.output, "emissive triangles") == 2);
    CHECK(count(r.output, "cameras") == 1);
    CHECK(line_starting(r.output, "camera 'camera': ").find("512x512 pixels") != std::string::npos);
    CHECK(count(r.output, "irradiance planes") == 0);
    CHECK(value_of(r.output, "diffraction") == "off (no material has extras.fsdiff.diffraction)");
    CHECK(r.output.find("wavelength") == std::string::npos);
    CHECK(r.output.find("visibility") == std::string::npos);
}

TEST_CASE("inspect: a diffracting box at 3.5 GHz", "[inspect][cli]") {
    const std::string dir = temp_dir("inspect_box");
    nlohmann::json settings = {{"frequency", kFrequency},
                               {"light_units", "radiometric"},
                               {"irradiance_planes", {kCoarsePlane}}};
    const std::string scene = write_box_scene(dir, settings);
    const std::string json = dir + "/report.json";
    const CliResult r = run_cli({"inspect", scene, "--json", json});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("warning") == std::string::npos);

    CHECK(count(r.output, "meshes") == 1);
    CHECK(count(r.output, "triangles") == 12);
    CHECK(count(r.output, "welded vertices") == 8);
    CHECK(count(r.output, "edges") == 18);
    CHECK(count(r.output, "boundary edges") == 0);
    CHECK(count(r.output, "non-manifold edges") == 0);
    CHECK(count(r.output, "feature edges") == 12);
    CHECK(count(r.output, "inconsistent-winding edges") == 0);
    CHECK(count(r.output, "point lights") == 1);
    CHECK(value_of(r.output, "diffraction") == "on (1 material, 1 mesh, 12 triangles)");
    CHECK(value_of(r.output, "diffracting materials") == "concrete");
    CHECK(line_starting(r.output, "diffracting mesh 'box/0': ") ==
          "diffracting mesh 'box/0': 12 triangles, 8 welded vertices, 18 edges, 0 boundary, 0 "
          "non-manifold, 12 feature, 0 inconsistent winding");

    const double lambda = fsdiff::wavelength_of_frequency(kFrequency);  // 0.0857 m
    const std::string wavelength = value_of(r.output, "wavelength");
    CHECK(std::stod(wavelength) == Approx(lambda).epsilon(1e-5));
    CHECK(wavelength.find("3.5e+09 Hz, from the scene") != std::string::npos);
    CHECK(std::stod(value_of(r.output, "footprint radius R_f")) ==
          Approx(75 * lambda).epsilon(1e-3));
    // The 12 sides are the candidates (the face diagonals are between coplanar faces).
    CHECK(count(r.output, "silhouette-candidate edges") == 12);
    CHECK(value_of(r.output, "candidate edge length") == "shortest 1 m, median 1 m, longest 1 m");

    // e_eff = min(1 m, 2 R_f = 12.8 m) = 1 m; the camera is 640x480 (4:3),
    // a pixel subtends 0.8 / 480 rad.
    const double width = 0.65 * lambda / 1.0;
    const double pixel = 0.8 / 480;
    char expected[512];
    std::snprintf(expected, sizeof expected,
                  "visibility of camera 'cam': pixel %.4g rad; lobe width %.4g rad = %.3g pixels: "
                  "visible",
                  pixel, width, width / pixel);
    CHECK(line_starting(r.output, "visibility of camera 'cam': ").rfind(expected, 0) == 0);
    std::snprintf(expected, sizeof expected,
                  "visibility of irradiance plane 'map': cell 5 m at 10 m from the diffracting "
                  "geometry = 0.5 rad; lobe width %.4g rad is 1/%.3g of a cell: the lobe's peak "
                  "is not resolved, but diffraction still carries power into geometric shadows "
                  "(keep it for shadowed cells)",
                  width, 0.5 / width);
    CHECK(line_starting(r.output, "visibility of irradiance plane 'map': ").rfind(expected, 0) ==
          0);

    // The JSON holds the same numbers.
    const nlohmann::json j = read_json(json);
    CHECK(j["meshes"] == 1);
    CHECK(j["triangles"] == 12);
    CHECK(j["welded_vertices"] == 8);
    CHECK(j["edges"] == 18);
    CHECK(j["boundary_edges"] == 0);
    CHECK(j["non_manifold_edges"] == 0);
    CHECK(j["feature_edges"] == 12);
    CHECK(j["inconsistent_winding_edges"] == 0);
    CHECK(j["lights"]["point"] == 1);
    CHECK(j["cameras"][0]["name"] == "cam");
    CHECK(j["cameras"][0]["width"] == 640);
    CHECK(j["cameras"][0]["height"] == 480);
    CHECK(j["irradiance_planes"][0]["cells"] == nlohmann::json({4, 4}));
    const nlohmann::json& d = j["diffraction"];
    CHECK(d["enabled"] == true);
    CHECK(d["materials"] == nlohmann::json({"concrete"}));
    CHECK(d["wavelength_m"].get<double>() == Approx(lambda).epsilon(1e-12));
    CHECK(d["frequency_hz"].get<double>() == Approx(kFrequency).epsilon(1e-12));
    CHECK(d["wavelength_source"] == "scene");
    CHECK(d["footprint_radius_m"].get<double>() == Approx(75 * lambda).epsilon(1e-12));
    CHECK(d["diffracting_meshes"][0]["feature_edges"] == 12);
    CHECK(d["candidate_edges"] == 12);
    CHECK(d["candidate_edge_length_m"]["median"].get<double>() == Approx(1.0));
    CHECK(d["lobe_width_rad"]["median_edge"].get<double>() == Approx(width).epsilon(1e-6));
    REQUIRE(d["sensors"].size() == 2);
    CHECK(d["sensors"][0]["kind"] == "camera");
    CHECK(d["sensors"][0]["resolution_rad"].get<double>() == Approx(pixel).epsilon(1e-6));
    CHECK(d["sensors"][0]["lobe_width_in_units"]["median_edge"].get<double>() ==
          Approx(width / pixel).epsilon(1e-6));
    CHECK(d["sensors"][0]["visible"] == true);
    CHECK(d["sensors"][1]["kind"] == "irradiance_plane");
    CHECK(d["sensors"][1]["resolution_rad"].get<double>() == Approx(0.5));
    CHECK(d["sensors"][1]["visible"] == false);
    CHECK(j["warnings"].empty());
}

TEST_CASE("inspect: the default wavelength is flagged", "[inspect][cli]") {
    const std::string dir = temp_dir("inspect_default_wavelength");
    const std::string scene = write_box_scene(dir, {{"light_units", "radiometric"}});
    const CliResult r = run_cli({"inspect", scene});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("warning: the scene sets neither extras.fsdiff.wavelength nor frequency") !=
          std::string::npos);
    const std::string wavelength = value_of(r.output, "wavelength");
    CHECK(std::stod(wavelength) == Approx(550e-9));
    CHECK(wavelength.find("the 550 nm default") != std::string::npos);
    // At 550 nm, R_f = 3 x 25 lambda = 41 um: the beam's footprint, not the
    // 1 m edge, limits the lobe to 0.65 / 150 rad = 2.6 pixels of 0.8 / 480 rad.
    CHECK(value_of(r.output, "candidate edge length") == "shortest 1 m, median 1 m, longest 1 m");
    CHECK(line_starting(r.output, "lobe width 0.65 lambda / min(e, 2 R_f = 8.25e-05 m): ") ==
          "lobe width 0.65 lambda / min(e, 2 R_f = 8.25e-05 m): median edge 0.004333 rad, "
          "shortest edge 0.004333 rad, longest edge 0.004333 rad");
    CHECK(line_starting(r.output, "visibility of camera 'cam': ")
              .rfind("visibility of camera 'cam': pixel 0.001667 rad; lobe width 0.004333 rad = "
                     "2.6 pixels: visible",
                     0) == 0);
}

TEST_CASE("inspect: bad input fails as render does", "[inspect][cli]") {
    const std::string dir = temp_dir("inspect_bad");
    for (const std::string& scene :
         {dir + "/missing.gltf", source_path("tests/inputs/not_gltf.gltf"),
          source_path("tests/inputs/index_out_of_range.gltf")}) {
        INFO(scene);
        const CliResult inspect = run_cli({"inspect", scene});
        const CliResult render = run_cli({"render", scene, "-o", dir + "/out.exr", "--quiet"});
        CHECK(inspect.exit_code == 1);
        CHECK(inspect.exit_code == render.exit_code);
        CHECK(inspect.output == render.output);
        CHECK(inspect.output.rfind("fsdiff: error: ", 0) == 0);
        CHECK(std::count(inspect.output.begin(), inspect.output.end(), '\n') == 1);
    }
    const CliResult bad_json =
        run_cli({"inspect", source_path("scenes/cornell_box.gltf"), "--json", dir + "/report.txt"});
    CHECK(bad_json.exit_code == 2);
    CHECK(bad_json.output.find("--json: expected a .json file name") != std::string::npos);
}

TEST_CASE("inspect: --help states the visibility formula", "[inspect][cli]") {
    const CliResult h = run_cli({"inspect", "--help"});
    CHECK(h.exit_code == 0);
    CHECK(h.output.find("--json") != std::string::npos);
    CHECK(h.output.find("0.65 lambda / e_eff") != std::string::npos);
    CHECK(h.output.find("yfov / height") != std::string::npos);
}
