#include <catch2/catch.hpp>
#include <set>

#include "core/rng.h"
#include "tests/support/stats.h"

using namespace fsdiff;

TEST_CASE("rng: uniform() stays below 1, not below 0, with mean 1/2 and variance 1/12", "[rng]") {
    Rng rng(42, 7);
    RunningStats s;
    for (int i = 0; i < 200000; ++i) {
        const float u = rng.uniform();
        REQUIRE(u >= 0.0f);
        REQUIRE(u < 1.0f);
        s.add(u);
    }
    CHECK(t_test(s, 0.5).p_value > 1e-4);
    CHECK(s.variance() == Approx(1.0 / 12.0).epsilon(0.01));
}

TEST_CASE("rng: pixel-sample streams are reproducible and distinct", "[rng]") {
    Rng a = Rng::for_sample(1, 10, 3), b = Rng::for_sample(1, 10, 3);
    for (int i = 0; i < 100; ++i)
        REQUIRE(a.next_u32() == b.next_u32());
    std::set<std::uint32_t> firsts;
    for (std::uint64_t pixel = 0; pixel < 64; ++pixel)
        for (std::uint64_t sample = 0; sample < 64; ++sample)
            firsts.insert(Rng::for_sample(1, pixel, sample).next_u32());
    // 4096 streams; a 32-bit collision among them has probability ~0.2 %.
    CHECK(firsts.size() >= 4094);
    CHECK(Rng::for_sample(1, 0, 0).next_u32() != Rng::for_sample(2, 0, 0).next_u32());
}
