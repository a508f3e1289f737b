#include <catch2/catch.hpp>
#include <filesystem>

#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;
namespace fs = std::filesystem;

namespace {
Image rgb_image(int width, int height, std::vector<float> pixels) {
    Image img;
    img.width = width;
    img.height = height;
    img.channel_names = {"R", "G", "B"};
    img.pixels = std::move(pixels);
    return img;
}
}  // namespace

TEST_CASE("image io: EXR round trip keeps float values and metadata", "[io]") {
    const std::string dir = test::temp_dir("image_io");
    std::vector<float> values;
    for (int i = 0; i < 45; ++i)
        values.push_back(1e-6f * static_cast<float>(i * i) + 1e3f * static_cast<float>(i % 2));
    Image img = rgb_image(5, 3, values);
    img.metadata = {{"fsdiff:spp", "7"}, {"fsdiff:note", "hello"}};
    write_exr(img, dir + "/a.exr");
    const Image back = read_image(dir + "/a.exr");
    REQUIRE(back.width == 5);
    REQUIRE(back.height == 3);
    REQUIRE(back.pixels == img.pixels);  // float EXR is lossless
    bool found = false;
    for (const auto& [k, v] : back.metadata)
        found |= (k == "fsdiff:note" && v == "hello");
    CHECK(found);
}

TEST_CASE("image io: a failed write leaves no file", "[io]") {
    const std::string dir = test::temp_dir("image_io_fail");
    const Image img = rgb_image(1, 1, {1, 2, 3});
    CHECK_THROWS_AS(write_exr(img, dir + "/missing/a.exr"), Error);
    CHECK_THROWS_AS(check_output_path(dir + "/missing/a.exr"), Error);
    CHECK_NOTHROW(check_output_path(dir + "/a.exr"));
    CHECK(fs::is_empty(dir));
}

TEST_CASE("image io: PNG preview applies exposure and the sRGB curve", "[io]") {
    const std::string dir = test::temp_dir("image_io_png");
    const Image img = rgb_image(3, 1, {0.0f, 0.0f, 0.0f, 0.25f, 0.25f, 0.25f, 4.0f, 4.0f, 4.0f});
    write_png_preview(img, dir + "/p.png", 1.0f);  // x2: 0, 0.5, 8 (clamped)
    const Image back = read_image(dir + "/p.png");
    CHECK(back.pixels[0] == 0.0f);
    // sRGB(0.5) = 0.7354; 8-bit rounding: 188/255.
    CHECK(back.pixels[3] == Approx(188.0f / 255.0f).margin(1e-6));
    CHECK(back.pixels[6] == 1.0f);
}
