// `fsdiff pattern` end to end (src/cli/pattern_command.cpp; the library
// side, fsdiff/pattern.h, in pattern_api_test.cpp).
//
// The scene is tests/inputs/valid_small.gltf: a 2 m quad in the plane
// y = 0 (x, z in [-1, 1], front normal +y, two triangles sharing the
// diagonal (1,0,-1)-(-1,0,1)). The beam passes through the middle of its
// edge x = 1, tilted so that the projected edge runs obliquely in the lobe
// frame and the face has a depth slope: the pattern is then not symmetric
// under a flip of either grid axis, and the pixel convention is testable.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "diffraction/lobe.h"
#include "fsdiff/image_io.h"
#include "tests/support/cli_runner.h"
#include "tests/support/stats.h"

using namespace fsdiff;
using namespace fsdiff::test;
namespace fs = std::filesystem;

namespace {

constexpr double kLambda = 1e-3;  // m (300 GHz); sigma = 25 lambda = 25 mm, R_f = 75 mm
const glm::dvec3 kPoint(1.0, 0.0, 0.0);
const glm::dvec3 kDir(0.3, -1.0, 0.5);

std::vector<std::string> pattern_args(const std::string& out, int res, double extent,
                                      const std::string& wavelength = "1e-3") {
    return {"pattern",      source_path("tests/inputs/valid_small.gltf"),
            "--point",      "1,0,0",
            "--dir",        "0.3,-1,0.5",
            "--wavelength", wavelength,
            "--res",        std::to_string(res),
            "--extent",     std::to_string(extent),
            "-o",           out};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

// The lobe the command should have built, from the quad's triangles written
// out here: only the triangle holding the edge x = 1 is within R_f of the
// point (the other one is 1/sqrt(2) m away), and its edge 2 (the diagonal)
// borders the other, coplanar, triangle.
diffraction::Lobe expected_lobe() {
    diffraction::FootprintTriangle tri;
    tri.v = {glm::dvec3(-1, 0, 1), glm::dvec3(1, 0, 1), glm::dvec3(1, 0, -1)};
    tri.neighbour_normal = {std::nullopt, std::nullopt, glm::dvec3(0, 4, 0)};
    diffraction::Beam beam;
    beam.p = kPoint;
    beam.d = glm::normalize(kDir);
    beam.wavelength_m = kLambda;
    beam.sigma_m = 25 * kLambda;
    return diffraction::Lobe(diffraction::build_aperture({tri}, beam));
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

bool is_vec(const nlohmann::json& j, std::size_t n) {
    if (!j.is_array() || j.size() != n)
        return false;
    for (const auto& x : j)
        if (!x.is_number())
            return false;
    return true;
}

// Runs several fsdiff processes at once, results in the order given. Each
// costs ~0.3 s before main() (the dynamic loader resolving the symbols of
// ~260 shared libraries), so independent runs overlap. A child may inherit
// another run's pipe, which only delays that reader's end of file until
// the child exits.
std::vector<CliResult> run_all(const std::vector<std::vector<std::string>>& runs) {
    std::vector<std::future<CliResult>> futures;
    for (const auto& args : runs)
        futures.push_back(std::async(std::launch::async, [args] { return run_cli(args); }));
    std::vector<CliResult> results;
    for (auto& f : futures)
        results.push_back(f.get());
    return results;
}

std::size_t lines_of(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST_CASE("pattern: a plate half covering the footprint", "[pattern][cli]") {
    const std::string dir = temp_dir("pattern_plate");
    const std::string exr = dir + "/lobe.exr", json = dir + "/lobe.json", png = dir + "/lobe.png";
    const int n = 24;
    const double extent = 0.1;
    const CliResult r =
        run_cli(with(pattern_args(exr, n, extent), {"--json", json, "--preview", png}));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("wrote " + exr) != std::string::npos);

    const Image image = read_image(exr);
    REQUIRE(image.width == n);
    REQUIRE(image.height == n);
    REQUIRE(image.channel_names == std::vector<std::string>{"Y"});
    const diffraction::Lobe lobe = expected_lobe();
    REQUIRE_FALSE(lobe.empty());
    double mismatch = 0, flipped_j = 0, transposed = 0, total = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // Pixel (i, j) is centred at xi = (-E + (i + 1/2) 2E/N, E - (j + 1/2) 2E/N).
            const double step = 2 * extent / n;
            const glm::dvec2 xi(-extent + (i + 0.5) * step, extent - (j + 0.5) * step);
            const double v = image.at(i, j, 0);
            REQUIRE(std::isfinite(v));
            REQUIRE(v >= 0.0);
            const double want = lobe.eval(xi);
            mismatch += std::abs(v - want);
            flipped_j += std::abs(v - lobe.eval({xi.x, -xi.y}));
            transposed += std::abs(v - lobe.eval({xi.y, xi.x}));
            total += want;
        }
    CHECK(total > 0.0);
    CHECK(mismatch <= 1e-6 * total);  // float storage of the same numbers
    // The test can tell the conventions apart: a flipped or transposed grid
    // would differ by much more than the tolerance above.
    CHECK(flipped_j > 0.05 * total);
    CHECK(transposed > 0.05 * total);

    const nlohmann::json j = read_json(json);
    for (const char* key : {"t", "b", "d"})
        CHECK(is_vec(j[key], 3));
    for (const char* key : {"wavelength_m", "sigma_m", "P_A", "P0_hat", "D", "Q",
                            "footprint_radius_m", "integral_g", "integral_g_error"})
        CHECK(j[key].is_number());
    CHECK(j["wavelength_m"].get<double>() == kLambda);
    CHECK(j["sigma_m"].get<double>() == Approx(25 * kLambda).epsilon(1e-12));
    CHECK(j["footprint_radius_m"].get<double>() == Approx(75 * kLambda).epsilon(1e-12));
    CHECK(j["d"][1].get<double>() == Approx(glm::normalize(kDir).y).epsilon(1e-12));
    // The edge passes through the beam centre: about half the power.
    CHECK(j["P_A"].get<double>() == Approx(0.5).margin(0.05));
    CHECK(j["P_A"].get<double>() == Approx(lobe.intercepted_power()).epsilon(1e-9));
    CHECK(j["D"].get<double>() >= 0.0);
    CHECK(j["D"].get<double>() <= 1.0);
    REQUIRE(j["edges"].is_array());
    CHECK(j["edge_count"].get<std::size_t>() == j["edges"].size());
    CHECK(j["edges"].size() == lobe.aperture().edges.size());
    for (const auto& e : j["edges"]) {
        CHECK(is_vec(e["v"], 2));
        CHECK(is_vec(e["e"], 2));
        CHECK(is_vec(e["a"], 2));
        CHECK(is_vec(e["b"], 2));
        CHECK(e["power"].get<double>() >= 0.0);
    }
    const double integral = j["integral_g"].get<double>();
    CHECK(std::isfinite(integral));
    CHECK(integral > 0.0);
    CHECK(j["integral_g_error"].get<double>() < 0.01 * integral);

    const Image preview = read_image(png);
    CHECK(preview.width > 256);  // the grid upscaled to >= 256 px, plus the colour bar
    CHECK(preview.height >= 256);
    CHECK(j["preview_db_range"][1].get<double>() ==
          Approx(10 * std::log10(j["peak_g"].get<double>())));
    for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".partial-") == std::string::npos);
}

TEST_CASE("pattern: samples from the lobe's sampler average to the integral of g",
          "[pattern][cli]") {
    const std::string dir = temp_dir("pattern_samples");
    const std::string exr = dir + "/lobe.exr", json = dir + "/lobe.json", csv = dir + "/s.csv";
    const int count = 20000;
    const CliResult r = run_cli(
        with(pattern_args(exr, 4, 0.2, "2e-2"), {"--json", json, "--samples", std::to_string(count),
                                                 "--samples-csv", csv, "--seed", "7", "-q"}));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.empty());

    std::ifstream in(csv);
    std::string line;
    REQUIRE(std::getline(in, line));
    CHECK(line == "xi_x,xi_y,weight");
    RunningStats weights;
    int rows = 0;
    while (std::getline(in, line)) {
        ++rows;
        std::stringstream s(line);
        double x = 0, y = 0, w = 0;
        char c1 = 0, c2 = 0;
        s >> x >> c1 >> y >> c2 >> w;
        REQUIRE(!s.fail());
        REQUIRE(c1 == ',');
        REQUIRE(c2 == ',');
        REQUIRE(std::isfinite(w));
        REQUIRE(w >= 0.0);
        if (x * x + y * y >= 1.0)
            CHECK(w == 0.0);
        weights.add(w);
    }
    CHECK(rows == count);
    // E[weight] = int g_xi d^2xi over the disk, which the JSON records by
    // quadrature. Allowed: 5 standard errors of the sample mean (a false
    // failure about once in 1.7 million runs for a normal mean; the seed is
    // fixed, so the run is repeatable) plus twice the quadrature's own error
    // estimate.
    const double integral = read_json(json)["integral_g"].get<double>();
    const double error = read_json(json)["integral_g_error"].get<double>();
    INFO("mean weight " << weights.mean() << " +- " << weights.std_error() << ", integral "
                        << integral << " +- " << error);
    CHECK(std::abs(weights.mean() - integral) <= 5 * weights.std_error() + 2 * error);
    CHECK(weights.std_error() < 0.05 * integral);  // the check above has teeth

    // The same seed gives the same file.
    const std::string csv2 = dir + "/s2.csv";
    REQUIRE(run_cli(with(pattern_args(dir + "/lobe2.exr", 4, 0.2, "2e-2"),
                         {"--samples", "50", "--samples-csv", csv2, "--seed", "7", "-q"}))
                .exit_code == 0);
    std::ifstream a(csv), b(csv2);
    std::string la, lb;
    for (int i = 0; i < 51; ++i) {
        REQUIRE(std::getline(a, la));
        REQUIRE(std::getline(b, lb));
        CHECK(la == lb);
    }
}

TEST_CASE("pattern: a point whose footprint holds no edge gives a zero lobe", "[pattern][cli]") {
    const std::string dir = temp_dir("pattern_empty");
    // 10 m above the quad, and in the middle of it (the footprint wholly covered).
    const std::vector<std::string> points = {"0,10,0", "0,0,0"};
    std::vector<std::vector<std::string>> runs;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string sub = dir + "/" + std::to_string(i);
        fs::create_directory(sub);
        runs.push_back({"pattern", source_path("tests/inputs/valid_small.gltf"), "--point",
                        points[i], "--dir", "0,-1,0", "--frequency", "3e11", "--res", "8", "-o",
                        sub + "/lobe.exr", "--json", sub + "/lobe.json", "--preview",
                        sub + "/lobe.png"});
    }
    const std::vector<CliResult> results = run_all(runs);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const CliResult& r = results[i];
        const std::string sub = dir + "/" + std::to_string(i);
        const std::string exr = sub + "/lobe.exr", json = sub + "/lobe.json";
        INFO(points[i] << ": " << r.output);
        REQUIRE(r.exit_code == 0);
        CHECK(r.output.find("no silhouette edge") != std::string::npos);
        const Image image = read_image(exr);
        REQUIRE(image.pixels.size() == 64);
        for (const float v : image.pixels)
            CHECK(v == 0.0f);
        const nlohmann::json j = read_json(json);
        CHECK(j["D"].get<double>() == 0.0);
        CHECK(j["edge_count"].get<int>() == 0);
        CHECK(j["edges"].empty());
        CHECK(j["integral_g"].get<double>() == 0.0);
        CHECK(fs::exists(sub + "/lobe.png"));
    }
}

TEST_CASE("pattern: bad arguments are usage errors naming the option", "[pattern][cli]") {
    const std::string dir = temp_dir("pattern_usage");
    const std::string scene = source_path("tests/inputs/valid_small.gltf");
    const std::string exr = dir + "/lobe.exr";
    struct Case {
        std::vector<std::string> args;
        int exit_code;
        const char* names;  // what the one-line message must name
    };
    const auto pattern = [&](const std::string& point, const std::string& dir_,
                             const std::vector<std::string>& more) {
        return with({"pattern", scene, "--point", point, "--dir", dir_}, more);
    };
    const std::vector<std::string> lambda = {"--wavelength", "1e-3"};
    const std::vector<Case> cases = {
        {pattern("1,0,0", "0,-1,0", lambda), 2, "--output"},  // no -o
        {pattern("1,0,0", "0,-1,0", {"--wavelength", "1e-3", "--frequency", "3e11", "-o", exr}), 2,
         "--frequency"},
        {pattern("1,0,0", "0,-1,0", {"-o", exr}), 2, "--wavelength"},
        {pattern("1,0,0", "0,-1,0", {"--wavelength=-1e-3", "-o", exr}), 2, "--wavelength"},
        {pattern("1,0,0", "0,0,0", with(lambda, {"-o", exr})), 2, "--dir"},
        {pattern("1,abc,0", "0,-1,0", with(lambda, {"-o", exr})), 2, "--point"},
        {pattern("1,0", "0,-1,0", with(lambda, {"-o", exr})), 2, "--point"},
        {pattern("1,0,0", "0,-1,0", with(lambda, {"--res", "0", "-o", exr})), 2, "--res"},
        {pattern("1,0,0", "0,-1,0", with(lambda, {"--samples", "10", "-o", exr})), 2,
         "--samples-csv"},
        {pattern("1,0,0", "0,-1,0", with(lambda, {"--extent", "1.5", "-o", exr})), 2, "--extent"},
        {pattern("1,0,0", "0,-1,0", with(lambda, {"-o", dir + "/lobe.png"})), 2, "--output"},
        // A missing scene is an input error (exit 1) naming the file.
        {{"pattern", dir + "/nope.gltf", "--point", "0,0,0", "--dir", "0,-1,0", "--wavelength",
          "1e-3", "-o", exr},
         1,
         "nope.gltf"},
    };
    std::vector<std::vector<std::string>> runs;
    for (const Case& c : cases)
        runs.push_back(c.args);
    const std::vector<CliResult> results = run_all(runs);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        INFO(results[i].output);
        CHECK(results[i].exit_code == cases[i].exit_code);
        CHECK(results[i].output.find(cases[i].names) != std::string::npos);
        CHECK(lines_of(results[i].output) == 1);
    }
    CHECK(fs::is_empty(dir));
}

TEST_CASE("pattern: nothing is written when one output cannot be", "[pattern][cli]") {
    const std::string dir = temp_dir("pattern_unwritable");
    const std::string exr = dir + "/lobe.exr";
    fs::create_directory(dir + "/taken.json");  // a directory where the JSON should go
    const std::vector<std::string> jsons = {dir + "/no_such_dir/lobe.json", dir + "/taken.json"};
    std::vector<std::vector<std::string>> runs;
    for (const std::string& json : jsons)
        runs.push_back(
            with(pattern_args(exr, 8, 0.2), {"--json", json, "--preview", dir + "/lobe.png",
                                             "--samples", "10", "--samples-csv", dir + "/s.csv"}));
    const std::vector<CliResult> results = run_all(runs);
    for (std::size_t i = 0; i < jsons.size(); ++i) {
        const CliResult& r = results[i];
        const std::string& json = jsons[i];
        INFO(r.output);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find(json) != std::string::npos);
        CHECK_FALSE(fs::exists(exr));
        CHECK_FALSE(fs::exists(dir + "/lobe.png"));
        CHECK_FALSE(fs::exists(dir + "/s.csv"));
    }
    // Only the directory made above is left: no temporaries either.
    std::size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++entries;
    }
    CHECK(entries == 1);
}

TEST_CASE("pattern: --help lists every option", "[pattern][cli]") {
    const std::vector<CliResult> help = run_all({{"pattern", "--help"}, {"--help"}});
    const CliResult& h = help[0];
    CHECK(h.exit_code == 0);
    for (const char* flag :
         {"--point", "--dir", "--wavelength", "--frequency", "--sigma-wavelengths", "--extent",
          "--res", "--output", "--preview", "--db-range", "--json", "--samples", "--samples-csv",
          "--seed", "--quiet"})
        CHECK(h.output.find(flag) != std::string::npos);
    CHECK(help[1].output.find("pattern") != std::string::npos);
}
