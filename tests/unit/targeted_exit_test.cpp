// Exit points aimed at a point (diffraction::Lobe::sample_exit_point_toward,
// docs/ALGORITHM.md section 5): the connection of a lobe to a point light
// or a pinhole has the same mean with them as with the model's own exit
// points, and on a long edge seen from near field (where the pattern along
// the edge is narrower than the exit points' spread) far less variance.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/rng.h"
#include "diffraction/lobe.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/lobe_configurations.h"
#include "tests/support/stats.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

// What a connection from exit point e to the point y carries: the lobe
// towards y per unit solid angle over the squared distance.
double connection_value(const Lobe& lobe, const glm::dvec3& e, const glm::dvec3& y) {
    const glm::dvec3 v = y - e;
    const double r2 = glm::dot(v, v);
    const glm::dvec3 w = v / std::sqrt(r2);
    const double cos_o = glm::dot(w, lobe.aperture().d);
    return cos_o > 0.0 ? lobe.eval(lobe.to_xi(w)) * cos_o / r2 : 0.0;
}

struct Means {
    RunningStats model, targeted, attempts;
};

Means compare(const Lobe& lobe, const glm::dvec3& y, int n, std::uint64_t seed) {
    Means m;
    Rng rng(seed, 1);
    for (int i = 0; i < n; ++i) {
        int attempts = 0;
        const auto e = lobe.sample_exit_point(
            rng.uniform_double(), {rng.uniform_double(), rng.uniform_double()}, &attempts);
        m.model.add(e ? connection_value(lobe, *e, y) : 0.0);
        m.attempts.add(attempts);  // all 64 when none was found
        const auto t = lobe.sample_exit_point_toward(
            y, rng.uniform_double(),
            {rng.uniform_double(), rng.uniform_double(), rng.uniform_double()});
        m.targeted.add(t ? t->weight * connection_value(lobe, t->point, y) : 0.0);
    }
    return m;
}

}  // namespace

TEST_CASE("targeted exit points: the connection's mean is the model's", "[stat][diffraction]") {
    const double s = 25 * 500e-9;
    // An L-shaped plate: a concave corner, where the model redraws covered
    // points (the mean of the attempts restores the mean of its accepted ones).
    const Lobe l_lobe(build_aperture(test::l_shaped_plate(s), test::lobe_test_beam(25)));
    const auto configs = test::lobe_configurations();
    struct Case {
        const char* name;
        const Lobe* lobe;
        double scale;  // a length of the shape, m
    };
    // A half plane whose exit points are nearly all covered by a plate 2
    // sigma downstream that starts 0.015 sigma beyond its edge: about one
    // first attempt in 25 is uncovered, and the model's 64 attempts fail
    // one time in 14 (the mean of the attempts without those failures would
    // be 20 % short).
    auto covered = test::facing_rectangle(-9 * s, 0.0, -9 * s, 9 * s);
    const auto behind =
        test::facing_rectangle(0.015 * s, 9 * s, -9 * s, 9 * s, glm::dvec3(0, 0, 2 * s));
    covered.insert(covered.end(), behind.begin(), behind.end());
    const Lobe covered_lobe(build_aperture(covered, test::lobe_test_beam(25)));
    const std::vector<Case> cases = {{"L-shaped plate", &l_lobe, s},
                                     {"half plane, exits covered downstream", &covered_lobe, s},
                                     {configs[2].first, &configs[2].second, 5 * 500e-9},
                                     {configs[3].first, &configs[3].second, 5 * 500e-9}};
    // Targets at 100 and 3000 shape lengths, near the axis and 0.3 rad off it.
    const std::vector<glm::dvec3> directions = {glm::normalize(glm::dvec3(0.01, 0.02, 1.0)),
                                                glm::normalize(glm::dvec3(0.3, -0.1, 1.0))};
    for (const Case& c : cases) {
        REQUIRE_FALSE(c.lobe->empty());
        for (double distance : {100.0, 3000.0})
            for (const glm::dvec3& dir : directions) {
                const glm::dvec3 y = c.lobe->aperture().p + distance * c.scale * dir;
                const Means m = compare(*c.lobe, y, 200000, 7);
                const double targeted = m.targeted.mean() * m.attempts.mean();
                // The product's standard error, to first order.
                const double se = std::hypot(m.targeted.std_error() * m.attempts.mean(),
                                             m.targeted.mean() * m.attempts.std_error());
                INFO(c.name << ", target at " << distance << " lengths, direction " << dir.x << " "
                            << dir.y << ": model " << m.model.mean() << " +- "
                            << m.model.std_error() << ", targeted " << targeted << " +- " << se
                            << ", mean attempts " << m.attempts.mean());
                REQUIRE(m.model.mean() > 0.0);
                CHECK(std::abs(targeted - m.model.mean()) <
                      4.0 * std::hypot(se, m.model.std_error()));
                // A test with power: both within 5 % of their mean.
                CHECK(m.model.std_error() < 0.05 * m.model.mean());
                CHECK(se < 0.05 * m.model.mean());
            }
    }
    // The covered half plane's first attempts nearly always are.
    CHECK(compare(covered_lobe, covered_lobe.aperture().p + glm::dvec3(0, 0, 1), 20000, 9)
              .attempts.mean() > 10.0);
    // The L-shaped plate's first attempts are sometimes covered.
    CHECK(compare(l_lobe, l_lobe.aperture().p + glm::dvec3(0, 0, 1), 20000, 9).attempts.mean() >
          1.0);
}

TEST_CASE("targeted exit points: far less variance along a long edge in the near field",
          "[diffraction]") {
    // A half plane (a long straight edge) at sigma = 25 lambda, the target
    // 100 sigma away: the exit points spread over ~sigma along the edge move
    // the direction to the target by ~1e-2 rad, the pattern is ~1 / (2 k
    // sigma) = 3e-3 wide.
    const double s = 25 * 500e-9;
    const Lobe lobe(build_aperture(test::facing_rectangle(-9 * s, 0.0, -9 * s, 9 * s),
                                   test::lobe_test_beam(25)));
    REQUIRE_FALSE(lobe.empty());
    const glm::dvec3 y = lobe.aperture().p + 100 * s * glm::normalize(glm::dvec3(0.2, 0.01, 1.0));
    const Means m = compare(lobe, y, 100000, 11);
    const double model = m.model.std_dev() / m.model.mean();
    const double targeted = m.targeted.std_dev() / m.targeted.mean();
    INFO("relative standard deviation: model " << model << ", targeted " << targeted);
    CHECK(targeted < 0.5 * model);
}
