// Every malformed input gets one clear line naming the file and the problem,
// a non-zero exit code, no crash, and no output file.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include <functional>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

using namespace fsdiff::test;
namespace fs = std::filesystem;

namespace {

int count_lines(const std::string& s) {
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

void expect_failure(const std::vector<std::string>& args, int exit_code,
                    const std::string& must_contain, const std::string& output_file) {
    const CliResult r = run_cli(args);
    INFO(r.output);
    CHECK(r.exit_code == exit_code);
    CHECK(r.output.find(must_contain) != std::string::npos);
    CHECK(count_lines(r.output) == 1);
    CHECK_FALSE(fs::exists(output_file));
    // Nothing half-written either: no temporary left beside it.
    for (const auto& e : fs::directory_iterator(fs::path(output_file).parent_path()))
        CHECK(e.path().filename().string().find(".partial-") == std::string::npos);
}

}  // namespace

TEST_CASE("bad input: every malformed file in tests/inputs", "[cli][inputs]") {
    const std::string dir = temp_dir("bad_input");
    const std::string out = dir + "/out.exr";
    struct Case {
        const char* file;
        const char* message;
    };
    const Case cases[] = {
        {"not_gltf.gltf", "not a valid glTF 2.0 file"},
        {"not_gltf.glb", "no 'glTF' magic"},
        {"truncated.glb", "truncated binary glTF"},
        {"missing_buffer.gltf", "missing_buffer.bin"},
        {"short_buffer.gltf", "requestedBytes 108, but got 54"},
        {"index_out_of_range.gltf", "index 7 at position 5 is out of range (4 vertices)"},
        {"nan_position.gltf", "vertex 2 has a NaN or infinite coordinate"},
        {"inf_position.gltf", "vertex 2 has a NaN or infinite coordinate"},
        {"empty_scene.gltf", "empty scene"},
        {"required_extension.gltf", "KHR_draco_mesh_compression"},
        {"lines_mode.gltf", "mode 1 (LINES) is not supported"},
        {"accessor_out_of_bounds.gltf", "runs past the end of bufferView"},
        {"extras_unknown_key.gltf",
         "scenes[0].extras.fsdiff.sppp: unknown key; expected one of: spp"},
        {"extras_wrong_type.gltf", "scenes[0].extras.fsdiff.spp: expected an integer"},
        {"extras_bad_value.gltf",
         "scenes[0].extras.fsdiff.spp: expected an integer in [1, 16777216], got 0"},
        {"extras_material_unknown.gltf", "materials[0].extras.fsdiff.colour: unknown key"},
        {"does_not_exist.gltf", "no such file"},
    };
    for (const Case& c : cases) {
        SECTION(c.file) {
            const std::string input = source_path(std::string("tests/inputs/") + c.file);
            // The message starts with the file it is about.
            expect_failure({"render", input, "-o", out, "--spp", "1", "--resolution", "8x8"}, 1,
                           "error: " + input + ": ", out);
            expect_failure({"render", input, "-o", out, "--spp", "1", "--resolution", "8x8"}, 1,
                           c.message, out);
        }
    }
}

TEST_CASE("bad input: outputs that cannot or must not be written", "[cli][inputs]") {
    const std::string dir = temp_dir("bad_output");
    const std::string scene = source_path("tests/inputs/valid_small.gltf");
    SECTION("directory does not exist") {
        expect_failure({"render", scene, "-o", dir + "/no/such/dir/out.exr"}, 1, "does not exist",
                       dir + "/out.exr");
    }
    SECTION("directory not writable") {
        const std::string ro = dir + "/readonly";
        fs::create_directories(ro);
        fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
        // root ignores permission bits; the check is then meaningless here.
        if (geteuid() != 0)
            expect_failure({"render", scene, "-o", ro + "/out.exr"}, 1, "not writable",
                           ro + "/out.exr");
        fs::permissions(ro, fs::perms::owner_all);
    }
    SECTION("output path equal to an input path") {
        // A glTF file is recognised by its content, so one named .exr loads;
        // rendering onto it must be refused, not overwrite the scene.
        const std::string input = dir + "/scene.exr";
        fs::copy_file(scene, input);
        const auto size = fs::file_size(input);
        const CliResult r = run_cli({"render", input, "-o", input, "--spp", "1"});
        INFO(r.output);
        CHECK(r.exit_code == 2);
        CHECK(r.output.find("output path is an input") != std::string::npos);
        CHECK(fs::file_size(input) == size);
    }
    SECTION("usage errors exit with 2") {
        const std::string out = dir + "/out.exr";
        expect_failure({"render", scene, "-o", out, "--spp", "0"}, 2, "--spp", out);
        expect_failure({"render", scene, "-o", out, "--resolution", "12"}, 2, "WIDTHxHEIGHT", out);
        expect_failure({"render", scene, "-o", out, "--camera", "nope"}, 2,
                       "no camera named 'nope'", out);
        expect_failure({"render", scene, "-o", dir + "/out.png"}, 2, "expected a .exr file name",
                       out);
        expect_failure({"render", scene}, 2, "--output is required", out);
        expect_failure({"render", scene, "-o", out, "--seed=-1"}, 2, "--seed: expected an integer",
                       out);
        expect_failure({"render", scene, "-o", out, "--seed", "18446744073709551616"}, 2, "--seed",
                       out);
        expect_failure({"render", scene, "-o", out, "--seed", "1e23"}, 2, "--seed", out);
        expect_failure({"render", scene, "-o", out, "--bogus"}, 2, "--bogus", out);
        expect_failure({}, 2, "A subcommand is required", out);
    }
}

TEST_CASE("bad input: hostile files (from a review) fail cleanly", "[cli][inputs]") {
    // Each case edits tests/inputs/valid_small.gltf (nodes: 0 quad, 1 light,
    // 2 camera; scene 0 lists all three) in one way.
    const std::string dir = temp_dir("hostile");
    const std::string out = dir + "/out.exr";
    std::ifstream in(source_path("tests/inputs/valid_small.gltf"));
    const nlohmann::json base = nlohmann::json::parse(in);
    struct Case {
        const char* name;
        std::function<void(nlohmann::json&)> edit;
        const char* message;
    };
    const Case cases[] = {
        {"two_parents", [](nlohmann::json& j) { j["nodes"][1]["children"] = {0}; },
         "appears twice in the hierarchy"},
        {"cycle", [](nlohmann::json& j) { j["nodes"][0]["children"] = {0}; },
         "appears twice in the hierarchy"},
        {"stride_smaller_than_element",
         [](nlohmann::json& j) { j["bufferViews"][0]["byteStride"] = 4; },
         "is smaller than the element size"},
        {"offset_wraps_around",
         [](nlohmann::json& j) { j["bufferViews"][0]["byteOffset"] = 18446744073709551600ull; },
         "runs past the end of buffer"},
        {"huge_count",
         [](nlohmann::json& j) { j["accessors"][0]["count"] = 4611686018427387904ull; },
         "runs past the end of bufferView"},
        {"camera_scaled_to_zero",
         [](nlohmann::json& j) {
             j["nodes"][2]["scale"] = {0, 0, 0};
         },
         "is degenerate"},
        {"light_scaled_to_zero",
         [](nlohmann::json& j) {
             j["nodes"][1]["scale"] = {0, 0, 0};
         },
         "is degenerate"},
        {"far_away_mesh",
         [](nlohmann::json& j) {
             j["nodes"][0]["translation"] = {1e19, 0, 0};
         },
         "beyond 1e15 m"},
        {"negative_material",
         [](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["material"] = -5; },
         "negative material index"},
        {"aspect_ratio_absurd",
         [](nlohmann::json& j) { j["cameras"][0]["perspective"]["aspectRatio"] = 1e-30; },
         "aspectRatio"},
    };
    for (const Case& c : cases) {
        SECTION(c.name) {
            nlohmann::json j = base;
            c.edit(j);
            const std::string path = dir + "/" + c.name + ".gltf";
            std::ofstream(path) << j.dump();
            expect_failure({"render", path, "-o", out, "--spp", "1", "--resolution", "8x8"}, 1,
                           path, out);
            expect_failure({"render", path, "-o", out, "--spp", "1", "--resolution", "8x8"}, 1,
                           c.message, out);
        }
    }
    SECTION("JSON nested 100000 levels deep") {
        const std::string path = dir + "/deep.gltf";
        std::ofstream(path) << "{\"asset\": {\"version\": \"2.0\"}, \"extras\": "
                            << std::string(100000, '[') << std::string(100000, ']') << "}";
        expect_failure({"render", path, "-o", out}, 1, "nested more than", out);
    }
}
