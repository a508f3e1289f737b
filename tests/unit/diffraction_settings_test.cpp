// Diffraction settings: material and scene extras.fsdiff, irradiance
// planes, their validation, and the render command's flags.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fsdiff/error.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "render/diffraction_vertex.h"
#include "render/scene_data.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;
using test::source_path;

namespace {

// valid_small.gltf (a lit quad) with `edit` applied, written to a fresh file.
template <typename Edit>
std::string edited_scene(const std::string& name, Edit&& edit) {
    std::ifstream in(source_path("tests/inputs/valid_small.gltf"));
    nlohmann::json j = nlohmann::json::parse(in);
    // The buffer is external: point at the original.
    for (auto& b : j["buffers"])
        if (b.contains("uri") && b["uri"].get<std::string>().rfind("data:", 0) != 0)
            b["uri"] = source_path("tests/inputs/" + b["uri"].get<std::string>());
    edit(j);
    const std::string path = test::temp_dir(name) + "/" + name + ".gltf";
    std::ofstream(path) << j.dump();
    return path;
}

nlohmann::json& scene_extras(nlohmann::json& j) {
    return j["scenes"][0]["extras"]["fsdiff"];
}

nlohmann::json a_plane() {
    return {{"name", "map"},    {"center", {0, 0.5, 0}}, {"normal", {0, 1, 0}},
            {"up", {0, 0, -1}}, {"size", {2, 2}},        {"cells", {4, 3}}};
}

std::string load_error(const std::string& path) {
    try {
        load_scene(path);
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::Input);
        return e.what();
    }
    return "(loaded)";
}

}  // namespace

TEST_CASE("settings: material diffraction, frequency, lobe parameters and planes load",
          "[gltf][diffraction]") {
    const std::string path = edited_scene("diffraction_settings", [](nlohmann::json& j) {
        j["materials"][0]["extras"]["fsdiff"]["diffraction"] = true;
        auto& fx = scene_extras(j);
        fx["frequency"] = 3.5e9;
        fx["sigma_wavelengths"] = 10;
        fx["footprint_sigmas"] = 4;
        fx["max_edge_over_sigma"] = 0.5;
        fx["max_subdivision_depth"] = 6;
        fx["far_field_wavelengths"] = 30;
        fx["max_diffractions"] = 2;
        nlohmann::json p = a_plane();
        p["up"] = {0, 1, -1};  // made perpendicular to the normal
        p["hemisphere"] = true;
        fx["irradiance_planes"] = {p};
    });
    const auto s = load_scene(path);
    const detail::SceneData& d = s->data();
    CHECK(d.materials[0].diffraction);
    CHECK(d.materials[0].reflectance_hint == Approx(0.5f));
    CHECK(s->summary().diffracting_materials == 1);
    CHECK(s->summary().diffracting_meshes == 1);
    CHECK(s->summary().diffracting_triangles == 2);
    CHECK(d.footprint != nullptr);
    const DiffractionParameters& p = s->render_defaults().diffraction;
    CHECK(*p.wavelength_m == Approx(299792458.0 / 3.5e9));
    const DiffractionConfig c = resolve_diffraction(p);
    CHECK(c.sigma_m == Approx(10 * 299792458.0 / 3.5e9));
    CHECK(c.footprint_radius() == Approx(4 * c.sigma_m));
    CHECK(c.aperture.max_edge_over_sigma == 0.5);
    CHECK(c.aperture.max_subdivision_depth == 6);
    CHECK(c.far_field_m == Approx(30 * *p.wavelength_m));
    CHECK(c.max_diffractions == 2);
    REQUIRE(d.irradiance_planes.size() == 1);
    const IrradiancePlaneDesc& plane = d.irradiance_planes[0];
    CHECK(plane.name == "map");
    CHECK(plane.hemisphere);
    CHECK(plane.cells == std::array<int, 2>{4, 3});
    CHECK(plane.up[0] == 0.0);
    CHECK(plane.up[1] == Approx(0.0).margin(1e-15));
    CHECK(plane.up[2] == Approx(-1.0));
    CHECK(s->summary().irradiance_planes == std::vector<std::string>{"map"});

    // The plane renders: one channel, its cells, the lit quad below it.
    RenderSettings settings;
    settings.irradiance_plane = "map";
    settings.spp = 4;
    const Image img = render(*s, settings);
    CHECK(img.width == 4);
    CHECK(img.height == 3);
    CHECK(img.channel_names == std::vector<std::string>{"E"});
    settings.width = 8;
    CHECK_THROWS_AS(render(*s, settings), Error);  // a plane's size is its cells
}

TEST_CASE("settings: defaults when the scene says nothing", "[diffraction]") {
    const DiffractionConfig c = resolve_diffraction({});
    CHECK(c.wavelength_m == kDefaultWavelength_m);
    CHECK(c.sigma_m == Approx(25 * 550e-9));
    CHECK(c.aperture.footprint_sigmas == 3);
    CHECK(c.far_field_m == Approx(20 * 550e-9));
    CHECK(c.max_diffractions == 4);
    DiffractionParameters bad;
    bad.wavelength_m = -1;
    CHECK_THROWS_WITH(resolve_diffraction(bad), Catch::Contains("wavelength"));
    bad.wavelength_m = 1e-9 - 2e-9;  // all digits in the message, not "-0.000000"
    CHECK_THROWS_WITH(resolve_diffraction(bad), Catch::Contains("got -1.0000000000000001e-09"));
    bad = {};
    bad.max_diffractions = -1;
    CHECK_THROWS_WITH(resolve_diffraction(bad), Catch::Contains("max_diffractions"));
}

TEST_CASE("settings: bad diffraction extras are one-line input errors", "[gltf][diffraction]") {
    struct Case {
        const char* name;
        std::function<void(nlohmann::json&)> edit;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"material_not_bool",
         [](nlohmann::json& j) { j["materials"][0]["extras"]["fsdiff"]["diffraction"] = 1; },
         "materials[0].extras.fsdiff.diffraction: expected true or false, got 1"},
        {"both_wavelength_and_frequency",
         [](nlohmann::json& j) {
             scene_extras(j)["wavelength"] = 0.1;
             scene_extras(j)["frequency"] = 3e9;
         },
         "scenes[0].extras.fsdiff: give wavelength or frequency, not both"},
        {"zero_wavelength", [](nlohmann::json& j) { scene_extras(j)["wavelength"] = 0; },
         "scenes[0].extras.fsdiff.wavelength: expected a number in (0, 1000000], got 0"},
        {"frequency_too_low", [](nlohmann::json& j) { scene_extras(j)["frequency"] = 100; },
         "scenes[0].extras.fsdiff.frequency: expected a number in [299.792458, 1e+20], got 100"},
        {"plane_up_zero",
         [](nlohmann::json& j) {
             nlohmann::json p = a_plane();
             p["up"] = {0, 0, 0};
             scene_extras(j)["irradiance_planes"] = {p};
         },
         "irradiance_planes[0].up: expected a non-zero vector"},
        {"sigma_string", [](nlohmann::json& j) { scene_extras(j)["sigma_wavelengths"] = "25"; },
         "scenes[0].extras.fsdiff.sigma_wavelengths: expected a number"},
        {"sir", [](nlohmann::json& j) { scene_extras(j)["sir_candidates"] = 8; },
         "scenes[0].extras.fsdiff.sir_candidates: unknown key"},
        {"planes_not_array", [](nlohmann::json& j) { scene_extras(j)["irradiance_planes"] = 3; },
         "irradiance_planes: expected an array of objects, got 3"},
        {"plane_missing_cells",
         [](nlohmann::json& j) {
             nlohmann::json p = a_plane();
             p.erase("cells");
             scene_extras(j)["irradiance_planes"] = {p};
         },
         "scenes[0].extras.fsdiff.irradiance_planes[0].cells: missing"},
        {"plane_up_parallel",
         [](nlohmann::json& j) {
             nlohmann::json p = a_plane();
             p["up"] = {0, -2, 0};
             scene_extras(j)["irradiance_planes"] = {p};
         },
         "irradiance_planes[0].up: expected a vector not parallel to normal"},
        {"plane_zero_size",
         [](nlohmann::json& j) {
             nlohmann::json p = a_plane();
             p["size"] = {0, 1};
             scene_extras(j)["irradiance_planes"] = {p};
         },
         "irradiance_planes[0].size[0]: expected an array of 2 numbers in (0, 1e+30]"},
        {"plane_unknown_key",
         [](nlohmann::json& j) {
             nlohmann::json p = a_plane();
             p["resolution"] = 3;
             scene_extras(j)["irradiance_planes"] = {p};
         },
         "irradiance_planes[0].resolution: unknown key"},
        {"plane_duplicate_name",
         [](nlohmann::json& j) {
             scene_extras(j)["irradiance_planes"] = {a_plane(), a_plane()};
         },
         "irradiance_planes[1].name: a second irradiance plane named 'map'"},
    };
    for (const Case& c : cases) {
        const std::string message = load_error(edited_scene(c.name, c.edit));
        INFO(c.name << ": " << message);
        CHECK(message.find(c.expected) != std::string::npos);
        CHECK(message.find('\n') == std::string::npos);
    }
}

TEST_CASE("cli: render's diffraction and irradiance-plane flags", "[cli][diffraction]") {
    const std::string path = edited_scene("diffraction_cli", [](nlohmann::json& j) {
        j["materials"][0]["extras"]["fsdiff"]["diffraction"] = true;
        scene_extras(j)["wavelength"] = 0.01;
        scene_extras(j)["irradiance_planes"] = {a_plane()};
    });
    const std::string dir = test::temp_dir("diffraction_cli_out");
    SECTION("a radio map with its dB preview and stats") {
        const auto r =
            test::run_cli({"render", path, "--irradiance-plane", "map", "-o", dir + "/map.exr",
                           "--preview", dir + "/map.png", "--db-range", "-60,0", "--stats",
                           dir + "/s.json", "--spp", "4", "--frequency", "3e9", "-q"});
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
        std::ifstream in(dir + "/s.json");
        const nlohmann::json st = nlohmann::json::parse(in);
        CHECK(st["diffraction"] == true);
        CHECK(st["wavelength_m"].get<double>() == Approx(0.0999308193));
        CHECK(st["lobes"]["footprint_queries"].get<double>() >= 0);
        CHECK(std::ifstream(dir + "/map.png").good());
    }
    SECTION("usage errors exit 2 with one line") {
        const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
            {{"--wavelength", "1", "--frequency", "3e9"}, "give one of them"},
            {{"--wavelength", "-3"}, "--wavelength: expected a finite number > 0 (m), got '-3'"},
            {{"--frequency", "abc"}, "--frequency: expected a finite number > 0 (Hz)"},
            {{"--frequency", "200"}, "--frequency: expected a frequency in [299.792458, 1e+20] Hz"},
            {{"--sigma-wavelengths", "0"}, "--sigma-wavelengths: expected a finite number > 0"},
            {{"--irradiance-plane", "nope"},
             "no irradiance plane named 'nope' (the scene has: map)"},
            {{"--db-range", "-10,0"}, "--db-range: only for the preview of an --irradiance-plane"},
            {{"--irradiance-plane", "map", "--db-range", "0,-10"}, "LO,HI in dB with LO < HI"},
            {{"--irradiance-plane", "map", "--camera", "camera"}, "give one of them"},
        };
        for (const auto& [extra, expected] : bad) {
            std::vector<std::string> args = {"render", path, "-o", dir + "/x.exr", "--spp", "1"};
            args.insert(args.end(), extra.begin(), extra.end());
            const auto r = test::run_cli(args);
            INFO(r.output);
            CHECK(r.exit_code == 2);
            CHECK(r.output.find(expected) != std::string::npos);
            CHECK_FALSE(std::ifstream(dir + "/x.exr").good());
        }
    }
    SECTION("--no-diffraction") {
        const auto r = test::run_cli({"render", path, "-o", dir + "/off.exr", "--spp", "2",
                                      "--no-diffraction", "--stats", dir + "/off.json", "-q"});
        REQUIRE(r.exit_code == 0);
        std::ifstream in(dir + "/off.json");
        CHECK(nlohmann::json::parse(in)["diffraction"] == false);
    }
}
