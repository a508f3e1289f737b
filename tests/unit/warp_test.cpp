#include <catch2/catch.hpp>

#include "core/frame.h"
#include "core/rng.h"
#include "core/warp.h"
#include "tests/support/stats.h"

using namespace fsdiff;

TEST_CASE("warp: disk and hemisphere samples lie in their domains", "[warp]") {
    Rng rng(3, 0);
    for (int i = 0; i < 10000; ++i) {
        const vec2 u(rng.uniform(), rng.uniform());
        const vec2 d = square_to_disk(u);
        REQUIRE(glm::dot(d, d) <= 1.0f + 1e-6f);
        const vec3 w = square_to_cosine_hemisphere(u);
        REQUIRE(w.z >= 0.0f);
        REQUIRE(glm::length(w) == Approx(1.0f).epsilon(1e-5));
        REQUIRE(glm::length(square_to_uniform_sphere(u)) == Approx(1.0f).epsilon(1e-5));
    }
}

TEST_CASE("warp: triangle samples are uniform (moments of barycentrics)", "[warp]") {
    // For uniform points on a triangle, E[b1] = E[b2] = 1/3 and E[b1^2] = 1/6.
    Rng rng(5, 0);
    RunningStats m1, m2, sq;
    for (int i = 0; i < 200000; ++i) {
        const vec2 b = square_to_triangle(vec2(rng.uniform(), rng.uniform()));
        REQUIRE(b.x >= 0.0f);
        REQUIRE(b.y >= 0.0f);
        REQUIRE(b.x + b.y <= 1.0f + 1e-6f);
        m1.add(b.x);
        m2.add(b.y);
        sq.add(static_cast<double>(b.x) * static_cast<double>(b.x));
    }
    CHECK(t_test(m1, 1.0 / 3.0).p_value > 1e-4);
    CHECK(t_test(m2, 1.0 / 3.0).p_value > 1e-4);
    CHECK(t_test(sq, 1.0 / 6.0).p_value > 1e-4);
}

TEST_CASE("frame: orthonormal and right-handed for any normal", "[warp]") {
    Rng rng(9, 0);
    for (int i = 0; i < 10000; ++i) {
        vec3 n = square_to_uniform_sphere(vec2(rng.uniform(), rng.uniform()));
        if (i == 0)
            n = vec3(0, 0, -1);
        if (i == 1)
            n = vec3(0, 0, 1);
        const Frame f(n);
        REQUIRE(glm::dot(f.s, f.t) == Approx(0.0f).margin(1e-5));
        REQUIRE(glm::dot(f.s, f.n) == Approx(0.0f).margin(1e-5));
        REQUIRE(glm::length(f.s) == Approx(1.0f).epsilon(1e-5));
        REQUIRE(glm::dot(glm::cross(f.s, f.t), f.n) == Approx(1.0f).epsilon(1e-4));
        const vec3 w = glm::normalize(vec3(0.3f, -0.2f, 0.9f));
        REQUIRE(glm::length(f.to_world(f.to_local(w)) - w) < 1e-5f);
    }
}
