#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fsdiff/error.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "render/scene_data.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;
using test::source_path;

TEST_CASE("gltf: the Cornell box loads from .gltf and .glb identically", "[gltf]") {
    const auto a = load_scene(source_path("scenes/cornell_box.gltf"));
    const auto b = load_scene(source_path("scenes/cornell_box.glb"));
    CHECK(a->summary().triangles == 356);
    CHECK(a->summary().emissive_triangles == 2);
    CHECK(a->summary().cameras == std::vector<std::string>{"camera"});
    CHECK(a->summary().degenerate_skipped == 0);
    CHECK(a->render_defaults().spp == 64);
    CHECK(a->render_defaults().width == 512);
    CHECK(a->render_defaults().height == 512);
    REQUIRE(a->data().meshes.size() == b->data().meshes.size());
    for (std::size_t m = 0; m < a->data().meshes.size(); ++m) {
        REQUIRE(a->data().meshes[m].positions == b->data().meshes[m].positions);
        REQUIRE(a->data().meshes[m].triangles == b->data().meshes[m].triangles);
    }
    // Shaders chosen from the material parameters (registry.h).
    std::vector<std::string> names;
    for (const auto& mat : a->data().materials)
        names.push_back(mat.bsdf->name());
    CHECK(std::count(names.begin(), names.end(), "conductor") == 1);
    CHECK(std::count(names.begin(), names.end(), "dielectric") == 1);
    // The emitter: radiance = emissiveFactor * emissiveStrength.
    const auto& light = a->data().materials[3];
    CHECK(light.emission.x == Approx(17.0f));
    CHECK(light.emission.y == Approx(12.75f));
}

TEST_CASE("gltf: node hierarchy, lights and non-indexed meshes", "[gltf]") {
    const auto s = load_scene(source_path("scenes/point_light_room.gltf"));
    CHECK(s->summary().point_lights == 1);
    CHECK(s->summary().spot_lights == 1);
    // 422 triangle instances (counted independently from the file: meshes used by several nodes
    // count once per node).
    CHECK(s->summary().triangles == 422);
    // The table top is a child of the table node: its top face sits at y = 0.75 m.
    float top = -1;
    for (const auto& m : s->data().meshes)
        if (m.name.rfind("table_top", 0) == 0)
            for (const auto& p : m.positions)
                top = std::max(top, p.y);
    CHECK(top == Approx(0.75f).margin(1e-5));
    // Spot light pointing down: it lights a point below it, not one beside it.
    const auto& lights = s->data().lights;
    bool found_spot = false;
    for (const auto& l : lights) {
        const LightSample below = l->sample(vec3(0, 0.75f, -0.4f), vec2(0.5f));
        const LightSample aside = l->sample(vec3(2.0f, 2.4f, -0.4f), vec2(0.5f));
        if (below.delta && below.pdf > 0 && aside.pdf == 0 && below.target.y == Approx(2.5f)) {
            found_spot = true;
            // 5 W/sr on the axis at 1.75 m: E = I / r^2.
            CHECK(below.li.x == Approx(5.0f / (1.75f * 1.75f)).epsilon(1e-4));
        }
    }
    CHECK(found_spot);
}

TEST_CASE("gltf: zero-area triangles are skipped and counted in a warning", "[gltf]") {
    const auto s = load_scene(source_path("tests/inputs/zero_area.gltf"));
    CHECK(s->summary().degenerate_skipped == 3);
    CHECK(s->summary().triangles == 2);
    bool warned = false;
    for (const auto& w : s->summary().warnings)
        warned |= w.find("skipped 3 zero-area") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("gltf: input files are recorded (for the output-overwrite check)", "[gltf]") {
    const auto s = load_scene(source_path("scenes/cornell_box.gltf"));
    REQUIRE(s->input_files().size() == 2);
    CHECK(s->input_files()[1].find("cornell_box.bin") != std::string::npos);
}

TEST_CASE("gltf: errors are input errors naming the file", "[gltf]") {
    const std::string path = source_path("tests/inputs/lines_mode.gltf");
    try {
        load_scene(path);
        FAIL("no exception");
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::Input);
        CHECK(std::string(e.what()).find(path) == 0);
        CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
}

TEST_CASE("gltf: a scene without a camera gets a default one, with a warning", "[gltf]") {
    // valid_small.gltf without its camera (and without the node that holds it).
    std::ifstream in(source_path("tests/inputs/valid_small.gltf"));
    nlohmann::json j = nlohmann::json::parse(in);
    j.erase("cameras");
    for (auto& node : j["nodes"])
        node.erase("camera");
    const std::string path = test::temp_dir("no_camera") + "/no_camera.gltf";
    std::ofstream(path) << j.dump();
    const auto s = load_scene(path);
    CHECK(s->summary().cameras.empty());
    bool warned = false;
    for (const auto& w : s->summary().warnings)
        warned |= w.find("default camera") != std::string::npos;
    CHECK(warned);
    RenderSettings settings;
    settings.spp = 1;
    settings.width = settings.height = 16;
    const Image img = render(*s, settings);
    // The default camera frames the scene: the lit quad is in view.
    float brightest = 0;
    for (float v : img.pixels)
        brightest = std::max(brightest, v);
    CHECK(brightest > 0.0f);
}

TEST_CASE("gltf: files written by Blender's exporter load and render", "[gltf]") {
    // tests/inputs/exporters/ holds Blender 3.4's own export of a small scene
    // (tools/export_blender_scene.py): NORMAL and TEXCOORD attributes,
    // KHR_lights_punctual in photometric units, a glass material.
    const auto glb = load_scene(source_path("tests/inputs/exporters/blender_scene.glb"));
    const auto gltf = load_scene(source_path("tests/inputs/exporters/blender_scene.gltf"));
    // 1942 triangles: the sum of the index counts / 3 in the file.
    CHECK(glb->summary().triangles == 1942);
    CHECK(gltf->summary().triangles == 1942);
    CHECK(glb->summary().point_lights == 1);
    CHECK(glb->summary().directional_lights == 1);
    REQUIRE(glb->summary().cameras.size() == 1);
    // Blender wrote 200 W as 200 * 683 / (4 pi) = 10870.28 cd; fsdiff reads
    // candela back as W/sr with the same 683 lm/W.
    bool found = false;
    for (const auto& l : glb->data().lights) {
        const LightSample s = l->sample(vec3(1.5f, 3.0f - 1.0f, 1.5f), vec2(0.5f));
        if (!s.at_infinity && s.pdf > 0) {
            found = true;
            CHECK(s.li.x == Approx(10870.28261317645 / 683.0).epsilon(1e-5));
        }
    }
    CHECK(found);
    RenderSettings settings;
    settings.spp = 2;
    settings.width = 32;
    settings.height = 18;
    const Image img = render(*glb, settings);
    double sum = 0;
    for (float v : img.pixels)
        sum += static_cast<double>(v);
    CHECK(sum > 0.0);
}
