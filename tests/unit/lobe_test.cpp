// The lobe object (src/diffraction/lobe.h): tables, powers, the exactness of
// pdf() for what sample() does, the 0th-order estimate, exit points.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/rng.h"
#include "diffraction/lobe.h"
#include "diffraction/lobe_tables.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/lobe_configurations.h"
#include "tests/support/plane_quadrature.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

// Plates at sigma = 25 lambda for the tests of the powers.
std::vector<std::pair<const char*, std::vector<FootprintTriangle>>> plates() {
    const double s = 25 * 500e-9;
    return {
        {"square plate 1.4 sigma", test::facing_rectangle(-0.7 * s, 0.7 * s, -0.7 * s, 0.7 * s)},
        {"offset rectangle", test::facing_rectangle(0.3 * s, 1.7 * s, -0.6 * s, 0.7 * s)},
        {"half plane", test::facing_rectangle(0.2 * s, 9 * s, -9 * s, 9 * s)}};
}

double min_edge_k_length(const Lobe& lobe) {
    double m = 1e300;
    for (const EdgePiece& e : lobe.aperture().edges)
        m = std::min(m, lobe.aperture().k * std::max(e.mask_length, glm::length(e.e)));
    return m;
}
double max_edge_k_length(const Lobe& lobe) {
    double m = 0;
    for (const EdgePiece& e : lobe.aperture().edges)
        m = std::max(m, lobe.aperture().k * std::max(e.mask_length, glm::length(e.e)));
    return m;
}

}  // namespace

TEST_CASE("lobe tables: the square's integrals and the whole-plane constants agree",
          "[diffraction]") {
    // The table's square |zeta| <= Z contains the disk of radius Z and lies in
    // the disk of radius sqrt(2) Z, so S(plane) - T(square) lies between the
    // analytic tails (tools/lobe_constants.cpp) beyond those radii.
    const double z = tables::kExtent;
    auto tail1 = [](double r) { return 1 / (12 * kPiD * r) - 1 / (8 * kPiD * r * r); };
    auto tail2 = [](double r) { return 1 / (kPiD * r) - 1 / (2 * kPiD * r * r); };
    const double d1 = tables::kPlaneIntegral[0] - tables::kSquareIntegral[0];
    const double d2 = tables::kPlaneIntegral[1] - tables::kSquareIntegral[1];
    INFO("S1 - T1 = " << d1 << ", S2 - T2 = " << d2);
    CHECK(d1 > tail1(std::sqrt(2.0) * z) - 1e-9);
    CHECK(d1 < tail1(z) + 1e-9);
    CHECK(d2 > tail2(std::sqrt(2.0) * z) - 1e-9);
    CHECK(d2 < tail2(z) + 1e-9);
    // The pieces' constants start at the plane values and grow with the mask's width.
    CHECK(lobe_constant(1, 1.0) == tables::kPlaneIntegral[0]);
    CHECK(lobe_constant(2, 1.0) == tables::kPlaneIntegral[1]);
    double previous1 = 0, previous2 = 0;
    for (double s = 1.0; s < 5000.0; s *= 1.3) {
        CHECK(lobe_constant(1, s) >= previous1);
        CHECK(lobe_constant(2, s) >= previous2);
        previous1 = lobe_constant(1, s);
        previous2 = lobe_constant(2, s);
    }
    // alpha2^2 ~ 1/|zeta|^2 at 0: a mask s times wider removes ~log(s)/(2 pi) less.
    const double slope = (lobe_constant(2, 2048.0) - lobe_constant(2, 1024.0)) / std::log(2.0);
    CHECK(slope == Approx(1.0 / (4 * kPiD)).epsilon(0.02));
}

TEST_CASE("lobe: the empty lobe", "[diffraction]") {
    const Lobe none;
    CHECK(none.empty());
    CHECK(none.eval({0.1, 0.0}) == 0.0);
    CHECK(none.pdf({0.1, 0.0}) == 0.0);
    CHECK(none.sample(0.5, {0.5, 0.5}).weight == 0.0);
    CHECK(none.diffracted_ratio() == 0.0);
    CHECK_FALSE(none.sample_exit_point(0.3, {0.2, 0.7}).has_value());
    const Lobe covered(
        build_aperture(test::facing_rectangle(-5 * 12.5e-6, 5 * 12.5e-6, -5 * 12.5e-6, 5 * 12.5e-6),
                       test::lobe_test_beam(25)));
    CHECK(covered.empty());
    CHECK(covered.diffracted_ratio() == 0.0);
    // Edges that carry no amplitude: also empty.
    const Lobe dark(test::hand_aperture({test::edge_piece({0, 0}, {1, 0}, 0.0, 0.0)}, 1.0));
    CHECK(dark.empty());
}

TEST_CASE("lobe: sample() reports its own pdf and weight eval / pdf", "[diffraction]") {
    for (const auto& [name, lobe] : test::lobe_configurations()) {
        INFO(name);
        REQUIRE_FALSE(lobe.empty());
        Rng rng(7, 1);
        int propagating = 0;
        for (int i = 0; i < 2000; ++i) {
            const double us = rng.uniform_double();
            const glm::dvec2 u(rng.uniform_double(), rng.uniform_double());
            const LobeSample s = lobe.sample(us, u);
            REQUIRE(std::isfinite(s.xi.x));
            REQUIRE(std::isfinite(s.xi.y));
            REQUIRE(s.pdf > 0.0);
            CHECK(s.pdf == lobe.pdf(s.xi));
            if (glm::dot(s.xi, s.xi) < 1.0) {
                ++propagating;
                CHECK(s.weight == Approx(lobe.eval(s.xi) / s.pdf).epsilon(1e-12));
            } else {
                CHECK(s.weight == 0.0);
            }
        }
        CHECK(propagating > 1000);
    }
}

TEST_CASE("lobe: pdf() integrates to 1 over the plane", "[diffraction]") {
    for (const auto& [name, lobe] : test::lobe_configurations()) {
        // Everything the sampler draws lies in the disk that holds every
        // edge's table square, |xi| <= sqrt(2) Z / (k L).
        const double r_max = 1.5 * tables::kExtent / min_edge_k_length(lobe);
        const double r_scale = 0.3 / max_edge_k_length(lobe);
        // The pdf is discontinuous along every table cell's image, so the
        // adaptive rule is capped: its error is then ~1e-4, far below the
        // mistakes this test is for (a wrong Jacobian is a factor, a wrong
        // normalisation a few %, a missing sign half the mass).
        const double total = test::integrate_disk(
            [&](const glm::dvec2& xi) { return lobe.pdf(xi); }, r_max, r_scale, 120, 96, 1e-7, 2);
        INFO(name << ": integral of pdf = " << total);
        CHECK(std::abs(total - 1.0) < 5e-4);
    }
}

TEST_CASE("lobe: P0_hat is the integral of the Gaussian 0th-order estimate (B.14-B.16)",
          "[diffraction]") {
    for (const auto& [name, tris] : plates()) {
        const Lobe lobe(build_aperture(tris, test::lobe_test_beam(25)));
        REQUIRE_FALSE(lobe.empty());
        const Aperture& ap = lobe.aperture();
        // sigma_xi from the power-weighted length of the geometric edges.
        double sum = 0, weighted = 0;
        for (std::size_t j = 0; j < ap.edges.size(); ++j) {
            sum += lobe.edge_powers()[j];
            weighted += lobe.edge_powers()[j] * ap.edges[j].mask_length;
        }
        const double sigma_xi = std::sqrt(3.0) / (ap.k * weighted / sum);
        const auto& c = ap.inverse_peak_covariance;
        const double peak = std::norm(ap.psi0);
        auto i0 = [&](const glm::dvec2& xi) {
            const double quad =
                xi.x * xi.x * c[0] + xi.x * xi.y * (c[1] + c[2]) + xi.y * xi.y * c[3];
            return std::exp(-glm::dot(xi, xi) / (2 * sigma_xi * sigma_xi) - 0.5 * quad) * peak;
        };
        const double quadrature = test::integrate_disk(i0, 12 * sigma_xi, sigma_xi, 40, 32, 1e-14);
        INFO(name << ": P0_hat " << lobe.zeroth_order_power() << ", quadrature " << quadrature
                  << ", P_A " << lobe.intercepted_power() << ", D " << lobe.diffracted_ratio()
                  << ", Q " << lobe.quality());
        CHECK(lobe.zeroth_order_power() == Approx(std::min(quadrature, ap.power)).epsilon(1e-6));
        CHECK(lobe.diffracted_ratio() >= 0.0);
        CHECK(lobe.diffracted_ratio() <= 1.0);
        CHECK(lobe.quality() > 0.0);
    }
}

TEST_CASE("lobe: D against the quadrature of g (a report, not a bound)", "[diffraction]") {
    // docs/ALGORITHM.md section 4: int g_xi d^2xi is the true diffracted fraction;
    // D is the seed's estimate of it. This prints both (docs/DIFFRACTION.md
    // has the table); the checks are sanity bounds only, not accuracy claims.
    for (const auto& [name, tris] : plates()) {
        const Lobe lobe(build_aperture(tris, test::lobe_test_beam(25)));
        const double integral = test::integrate_disk(
            [&](const glm::dvec2& xi) { return lobe.eval(xi); }, 1.0, 0.01, 60, 48, 1e-9);
        WARN(name << ": D = " << lobe.diffracted_ratio() << ", int g = " << integral
                  << ", Q = " << lobe.quality());
        CHECK(integral > 0.0);
        CHECK(integral < 1.5);
        CHECK(std::abs(integral - lobe.diffracted_ratio()) < 0.5);
    }
}

TEST_CASE("lobe: exit points are never on the projected obstacle", "[diffraction]") {
    const double s = 25 * 500e-9;
    // An L-shaped plate (a concave corner) and a slit between two plates.
    const std::vector<FootprintTriangle> l_shape = test::l_shaped_plate(s);
    std::vector<FootprintTriangle> slit = test::facing_rectangle(-9 * s, -0.2 * s, -9 * s, 9 * s);
    const auto right = test::facing_rectangle(0.2 * s, 9 * s, -9 * s, 9 * s);
    slit.insert(slit.end(), right.begin(), right.end());
    struct Case {
        const char* name;
        std::vector<FootprintTriangle> tris;
        std::vector<std::array<double, 4>> rects;  // the obstacle as rectangles x0, x1, y0, y1
    };
    const std::vector<Case> cases = {
        {"L-shaped plate", l_shape, {{-1.0 * s, 0.0, -1.0 * s, 1.0 * s}, {0.0, s, -s, 0.0}}},
        {"slit", slit, {{-9 * s, -0.2 * s, -9 * s, 9 * s}, {0.2 * s, 9 * s, -9 * s, 9 * s}}}};
    for (const Case& c : cases) {
        INFO(c.name);
        const Beam b = test::lobe_test_beam(25);
        const Lobe lobe(build_aperture(c.tris, b));
        REQUIRE_FALSE(lobe.empty());
        const double rf = lobe.aperture().footprint_radius;
        Rng rng(3, 4);
        int found = 0;
        for (int i = 0; i < 4000; ++i) {
            const auto x = lobe.sample_exit_point(rng.uniform_double(),
                                                  {rng.uniform_double(), rng.uniform_double()});
            if (!x)
                continue;
            ++found;
            // World frame = lobe frame up to signs here (d = +z); test in world x, y.
            const glm::dvec3 local = *x - b.p;
            CHECK(local.z == 0.0);  // the plates lie in z = 0: the edges' depth
            bool inside = false;
            for (const auto& r : c.rects)
                inside = inside ||
                         (local.x > r[0] && local.x < r[1] && local.y > r[2] && local.y < r[3]);
            CHECK_FALSE(inside);
            // Near an edge: within the footprint grown by the largest push.
            CHECK(std::hypot(local.x, local.y) < rf + 0.25 * s);
        }
        CHECK(found > 3900);
    }
}

TEST_CASE("lobe: exit points of a sloped plate start at the depth of its edges", "[diffraction]") {
    // The plate tilted by 60 degrees (z = tan 60 y): every exit point lies
    // where the edge it came from is, pushed sideways by at most 25 % of the
    // piece, so its depth is within tan 60 times that push of the plane's.
    const auto configs = test::lobe_configurations();
    const Lobe& lobe = configs[3].second;
    REQUIRE(std::string(configs[3].first) == "plate tilted by 60 degrees");
    double longest = 0;
    for (const EdgePiece& e : lobe.aperture().edges)
        longest = std::max(longest, glm::length(e.e));
    Rng rng(8, 8);
    int found = 0;
    for (int i = 0; i < 1000; ++i) {
        const auto x = lobe.sample_exit_point(rng.uniform_double(),
                                              {rng.uniform_double(), rng.uniform_double()});
        if (!x)
            continue;
        ++found;
        CHECK(std::abs(x->z - std::sqrt(3.0) * x->y) <= std::sqrt(3.0) * 0.25 * longest * 1.0001);
    }
    CHECK(found > 950);
}
