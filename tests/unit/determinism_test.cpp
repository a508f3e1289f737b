// The same seed gives a bit-identical image for any thread count.
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "tests/support/cli_runner.h"

using namespace fsdiff;

TEST_CASE("determinism: identical images for 1, 2 and 3 threads", "[render]") {
    const auto scene = load_scene(test::source_path("scenes/cornell_box.gltf"));
    RenderSettings s;
    s.spp = 4;
    s.width = 40;
    s.height = 36;  // not a multiple of the tile size
    s.seed = 1234;
    s.threads = 1;
    const Image one = render(*scene, s);
    s.threads = 2;
    const Image two = render(*scene, s);
    s.threads = 3;
    const Image three = render(*scene, s);
    CHECK(one.pixels == two.pixels);
    CHECK(one.pixels == three.pixels);
    s.seed = 1235;
    const Image other = render(*scene, s);
    CHECK(one.pixels != other.pixels);
}

TEST_CASE("determinism: an image of one tile, its samples split over threads", "[render]") {
    // Fewer than 64 tiles: every tile's samples are cut into ranges that
    // threads share (tile_scheduler.cpp, sample_chunks); the cut and the order of
    // the sums do not depend on the thread count.
    const auto scene = load_scene(test::source_path("scenes/cornell_box.gltf"));
    RenderSettings s;
    s.spp = 37;  // not a multiple of the number of ranges
    s.width = 5;
    s.height = 3;
    s.seed = 99;
    std::vector<float> first;
    for (int threads : {1, 2, 3}) {
        s.threads = threads;
        const Image img = render(*scene, s);
        if (first.empty())
            first = img.pixels;
        CHECK(img.pixels == first);
    }
}
