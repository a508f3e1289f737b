#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fsdiff/image_io.h"
#include "fsdiff/version.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;
using namespace fsdiff::test;
namespace fs = std::filesystem;

namespace {
std::string metadata(const Image& image, const std::string& key) {
    for (const auto& [k, v] : image.metadata)
        if (k == key)
            return v;
    return "";
}
}  // namespace

TEST_CASE("cli: --version and --help", "[cli]") {
    const CliResult v = run_cli({"--version"});
    CHECK(v.exit_code == 0);
    CHECK(v.output.find(version_string()) != std::string::npos);
    const CliResult h = run_cli({"--help"});
    CHECK(h.exit_code == 0);
    CHECK(h.output.find("render") != std::string::npos);
    const CliResult rh = run_cli({"render", "--help"});
    CHECK(rh.exit_code == 0);
    for (const char* flag : {"--spp", "--threads", "--seed", "--max-depth", "--resolution",
                             "--camera", "--preview", "--stats", "--quiet", "--progress"})
        CHECK(rh.output.find(flag) != std::string::npos);
}

TEST_CASE("cli: render writes the EXR with metadata, the PNG and the stats", "[cli]") {
    const std::string dir = temp_dir("cli_render");
    const std::string exr = dir + "/out.exr", png = dir + "/out.png", json = dir + "/stats.json";
    const CliResult r =
        run_cli({"render", source_path("tests/inputs/valid_small.gltf"), "-o", exr, "--preview",
                 png, "--stats", json, "--spp", "3", "--seed", "11", "--resolution", "24x16",
                 "--threads", "2", "--max-depth", "2", "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.empty());  // --quiet
    const Image image = read_image(exr);
    CHECK(image.width == 24);
    CHECK(image.height == 16);
    CHECK(image.channels() == 3);
    CHECK(metadata(image, "fsdiff:spp") == "3");
    CHECK(metadata(image, "fsdiff:seed") == "11");
    CHECK(metadata(image, "fsdiff:scene").find("valid_small.gltf") != std::string::npos);
    CHECK(!metadata(image, "fsdiff:render_seconds").empty());
    CHECK(metadata(image, "Software").find(version_string()) != std::string::npos);
    const Image preview = read_image(png);
    CHECK(preview.width == 24);
    std::ifstream in(json);
    const auto stats = nlohmann::json::parse(in);
    CHECK(stats["spp"] == 3);
    CHECK(stats["threads"] == 2);
    CHECK(stats["rays"]["camera"] == 24 * 16 * 3);
    CHECK(stats["rays"]["total"].get<double>() >= 24 * 16 * 3);
    CHECK(stats["samples_per_second"].get<double>() > 0);
    for (const char* phase : {"load", "build", "render", "write"})
        CHECK(stats["seconds"].contains(phase));
    // No temporaries left behind.
    for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".partial-") == std::string::npos);
}

TEST_CASE("cli: the scene's camera is selectable by name", "[cli]") {
    // valid_small.gltf with a second camera node looking at the quad from elsewhere.
    const std::string dir = temp_dir("cli_camera");
    std::ifstream in(source_path("tests/inputs/valid_small.gltf"));
    nlohmann::json j = nlohmann::json::parse(in);
    j["cameras"].push_back({{"name", "side"},
                            {"type", "perspective"},
                            {"perspective", {{"yfov", 0.5}, {"znear", 0.01}}}});
    j["nodes"].push_back({{"name", "side_node"},
                          {"camera", 1},
                          {"translation", {2.5, 0.3, 0.0}},
                          {"rotation", {0.0, 0.7071067811865476, 0.0, 0.7071067811865476}}});
    j["scenes"][0]["nodes"].push_back(j["nodes"].size() - 1);
    const std::string scene = dir + "/two_cameras.gltf";
    std::ofstream(scene) << j.dump();
    auto render_with = [&](const std::vector<std::string>& extra, const std::string& name) {
        std::vector<std::string> args = {"render", scene, "-o",           dir + "/" + name + ".exr",
                                         "--spp",  "2",   "--resolution", "16x16",
                                         "-q"};
        args.insert(args.end(), extra.begin(), extra.end());
        const CliResult r = run_cli(args);
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
        return read_image(dir + "/" + name + ".exr");
    };
    const Image first = render_with({}, "default");
    const Image by_camera_name = render_with({"--camera", "side"}, "side");
    const Image by_node_name = render_with({"--camera", "side_node"}, "side_node");
    CHECK(metadata(first, "fsdiff:camera") == "camera");
    CHECK(metadata(by_camera_name, "fsdiff:camera") == "side");
    CHECK(by_camera_name.pixels != first.pixels);
    CHECK(by_node_name.pixels == by_camera_name.pixels);
}

TEST_CASE("cli: Ctrl-C stops the render cleanly and writes nothing", "[cli]") {
    const std::string dir = temp_dir("cli_interrupt");
    const std::string exr = dir + "/out.exr";
    // The progress bar's first "%" is drawn after the first tile: the
    // render is running and the handler is installed.
    const CliResult r =
        run_cli_interrupted({"render", source_path("scenes/cornell_box.gltf"), "-o", exr, "--spp",
                             "100000", "--resolution", "64x64", "--progress"},
                            "%");
    INFO(r.output);
    CHECK(r.exit_code == 130);
    CHECK(r.output.find("interrupted") != std::string::npos);
    CHECK_FALSE(fs::exists(exr));
    CHECK(fs::is_empty(dir));
}

TEST_CASE("cli: --light-paths is a camera's and needs a black background", "[cli]") {
    const std::string dir = temp_dir("cli_light_paths");
    const std::string canyon = source_path("scenes/street_canyon.gltf");
    const CliResult ok =
        run_cli({"render", canyon, "-o", dir + "/ok.exr", "--spp", "2", "--resolution", "24x16",
                 "--light-paths", "diffracted", "--stats", dir + "/ok.json", "-q"});
    INFO(ok.output);
    REQUIRE(ok.exit_code == 0);
    std::ifstream in(dir + "/ok.json");
    const auto stats = nlohmann::json::parse(in);
    REQUIRE(stats.contains("carried"));  // the lit street, at least
    CHECK(stats["carried"].contains("light_paths"));
    const CliResult plane = run_cli({"render", canyon, "-o", dir + "/plane.exr",
                                     "--irradiance-plane", "map", "--light-paths", "all", "-q"});
    CHECK(plane.exit_code != 0);
    CHECK(plane.output.find("--light-paths: is for cameras") != std::string::npos);
    // valid_small.gltf with a grey background.
    std::ifstream small(source_path("tests/inputs/valid_small.gltf"));
    nlohmann::json j = nlohmann::json::parse(small);
    j["scenes"][0]["extras"]["fsdiff"]["background"] = {0.1, 0.1, 0.1};
    const std::string scene = dir + "/grey_background.gltf";
    std::ofstream(scene) << j.dump();
    const CliResult grey =
        run_cli({"render", scene, "-o", dir + "/grey.exr", "--light-paths", "all", "-q"});
    CHECK(grey.exit_code != 0);
    CHECK(grey.output.find("needs a black background") != std::string::npos);
    CHECK(!fs::exists(dir + "/grey.exr"));
}

TEST_CASE("cli: a camera's --connections are mis or off, without light paths", "[cli]") {
    const std::string dir = temp_dir("cli_camera_connections");
    const std::string canyon = source_path("scenes/street_canyon.gltf");
    const CliResult ok =
        run_cli({"render", canyon, "-o", dir + "/ok.exr", "--spp", "2", "--resolution", "24x16",
                 "--connections", "mis", "--stats", dir + "/ok.json", "-q"});
    INFO(ok.output);
    REQUIRE(ok.exit_code == 0);
    std::ifstream in(dir + "/ok.json");
    const auto stats = nlohmann::json::parse(in);
    REQUIRE(stats.contains("carried"));
    CHECK(stats["carried"].contains("connections"));
    const CliResult only = run_cli({"render", canyon, "-o", dir + "/only.exr", "--connections",
                                    "only", "--resolution", "24x16", "-q"});
    CHECK(only.exit_code != 0);
    CHECK(only.output.find("--connections only: is for irradiance planes") != std::string::npos);
    const CliResult both =
        run_cli({"render", canyon, "-o", dir + "/both.exr", "--connections", "mis", "--light-paths",
                 "diffracted", "--resolution", "24x16", "-q"});
    CHECK(both.exit_code != 0);
    CHECK(both.output.find("cannot be combined with --light-paths") != std::string::npos);
    CHECK(!fs::exists(dir + "/only.exr"));
    CHECK(!fs::exists(dir + "/both.exr"));
}
