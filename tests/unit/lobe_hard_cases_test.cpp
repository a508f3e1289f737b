// The lobe on hard geometry and extreme scales (VERIFICATION.md, "Hard
// geometry"): whatever the input, the lobe is finite, its pdf positive where
// it samples, D in [0, 1], and it does not depend on where the scene is.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/rng.h"
#include "diffraction/lobe.h"
#include "tests/support/diffraction_shapes.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9, kSigma = 25 * kLambda;

Beam beam_along(const glm::dvec3& d, const glm::dvec3& p = glm::dvec3(0.0),
                double wavelength = kLambda, double sigma = kSigma) {
    Beam b;
    b.p = p;
    b.d = glm::normalize(d);
    b.wavelength_m = wavelength;
    b.sigma_m = sigma;
    return b;
}

// Every number the lobe reports is finite, D in [0, 1], and eval, pdf and
// samples are finite and consistent on a spread of directions.
void check_sane(const Lobe& lobe) {
    const double d = lobe.diffracted_ratio();
    CHECK(d >= 0.0);
    CHECK(d <= 1.0);
    CHECK(std::isfinite(lobe.quality()));
    CHECK(std::isfinite(lobe.zeroth_order_power()));
    for (double p : lobe.edge_powers())
        CHECK((std::isfinite(p) && p >= 0.0));
    Rng rng(1, 1);
    for (int i = 0; i < 300; ++i) {
        const glm::dvec2 xi(2 * rng.uniform_double() - 1, 2 * rng.uniform_double() - 1);
        const double g = lobe.eval(xi), p = lobe.pdf(xi);
        CHECK((std::isfinite(g) && g >= 0.0));
        CHECK((std::isfinite(p) && p >= 0.0));
        const LobeSample s =
            lobe.sample(rng.uniform_double(), {rng.uniform_double(), rng.uniform_double()});
        CHECK((std::isfinite(s.weight) && s.weight >= 0.0));
        if (!lobe.empty()) {
            CHECK(s.pdf > 0.0);
        }
    }
    // Along axes and at the centre, where canonical coordinates vanish.
    for (const glm::dvec2 xi :
         {glm::dvec2(0.0), glm::dvec2(-0.0, 0.0), glm::dvec2(1e-12, 0.0), glm::dvec2(0.0, 1e-9),
          glm::dvec2(0.3, 0.0), glm::dvec2(0.0, -0.3)}) {
        CHECK(std::isfinite(lobe.eval(xi)));
        CHECK(std::isfinite(lobe.pdf(xi)));
    }
}

}  // namespace

TEST_CASE("lobe hard cases: degenerate and duplicate triangles, end-on edges", "[diffraction]") {
    auto tris = test::facing_rectangle(0.2 * kSigma, 1.5 * kSigma, -0.5 * kSigma, 0.8 * kSigma);
    const Lobe clean(build_aperture(tris, beam_along({0, 0, 1})));
    REQUIRE_FALSE(clean.empty());
    // A zero-area triangle (collinear), one with a repeated vertex, a NaN one:
    // skipped, the lobe is unchanged.
    const glm::dvec3 a(0.3 * kSigma, 0, 0), b(0.6 * kSigma, 0, 0), c(0.9 * kSigma, 0, 0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto noisy = tris;
    noisy.push_back({{a, b, c}, {}});
    noisy.push_back({{a, a, c}, {}});
    noisy.push_back({{a, glm::dvec3(nan, 0, 0), c}, {}});
    const Lobe same(build_aperture(noisy, beam_along({0, 0, 1})));
    CHECK(same.aperture().edges.size() == clean.aperture().edges.size());
    CHECK(same.eval({0.05, 0.02}) == clean.eval({0.05, 0.02}));
    check_sane(same);
    // A triangle seen exactly edge-on (its plane contains d) and an edge seen
    // end-on (parallel to d): nothing of them enters, no singular Xi.
    auto side = tris;
    side.push_back({{glm::dvec3(0.2 * kSigma, 0, 0), glm::dvec3(0.2 * kSigma, 0, kSigma),
                     glm::dvec3(0.2 * kSigma, kSigma, 0)},
                    {}});
    const Lobe with_side(build_aperture(side, beam_along({0, 0, 1})));
    check_sane(with_side);
    CHECK(with_side.aperture().edges.size() == clean.aperture().edges.size());
    // A tetrahedron with one edge along the beam: its projection is a
    // triangle, the end-on edge projects to a point.
    const glm::dvec3 p0(0.3 * kSigma, 0.1 * kSigma, -0.5 * kSigma),
        p1(0.3 * kSigma, 0.1 * kSigma, 0.5 * kSigma), p2(1.2 * kSigma, 0.2 * kSigma, 0.0),
        p3(0.5 * kSigma, 1.1 * kSigma, 0.1 * kSigma);
    const std::vector<FootprintTriangle> tet = {
        {{p0, p2, p1}, {}}, {{p0, p1, p3}, {}}, {{p0, p3, p2}, {}}, {{p1, p2, p3}, {}}};
    check_sane(Lobe(build_aperture(tet, beam_along({0, 0, 1}))));
}

TEST_CASE("lobe hard cases: open, non-manifold and T-junction meshes, coplanar neighbours",
          "[diffraction]") {
    // Open: a single triangle with boundary edges (FootprintTriangle without
    // neighbours). Non-manifold edges are passed as boundaries of each face
    // (docs/DIFFRACTION.md): three faces on one edge.
    const glm::dvec3 a(0, 0, 0), b(kSigma, 0, 0), c(0, kSigma, 0), d(0, -kSigma, 0.3 * kSigma),
        e(0.5 * kSigma, 0.5 * kSigma, -0.4 * kSigma);
    const std::vector<FootprintTriangle> fan = {{{a, c, b}, {}}, {{a, b, d}, {}}, {{a, e, b}, {}}};
    check_sane(Lobe(build_aperture(fan, beam_along({0.1, 0.2, 1.0}))));
    // A T-junction: one big triangle next to two small ones whose shared
    // vertex lies on the big one's edge (no adjacency across the junction).
    const glm::dvec3 m(0.5 * kSigma, 0.5 * kSigma, 0), f(kSigma, kSigma, 0);
    const std::vector<FootprintTriangle> t_junction = {
        {{a, c, b}, {}}, {{b, m, f}, {}}, {{m, c, f}, {}}};
    check_sane(Lobe(build_aperture(t_junction, beam_along({0, 0, 1}))));
    // Coplanar neighbours: their shared edge is not a silhouette, so a plate
    // split into many coplanar triangles has the lobe of the plate.
    const auto plate =
        test::facing_rectangle(0.2 * kSigma, 1.5 * kSigma, -0.5 * kSigma, 0.8 * kSigma);
    const Lobe whole(build_aperture(plate, beam_along({0, 0, 1})));
    check_sane(whole);
    // With d = +z the frame is the world's (beam_frame): every piece lies on
    // the rectangle's boundary, none on the shared diagonal.
    REQUIRE(whole.aperture().t.x == 1.0);
    REQUIRE(whole.aperture().b.y == 1.0);
    for (const EdgePiece& ep : whole.aperture().edges) {
        const double tol = 1e-9 * kSigma;
        const bool on_boundary =
            std::abs(ep.v.x - 0.2 * kSigma) < tol || std::abs(ep.v.x - 1.5 * kSigma) < tol ||
            std::abs(ep.v.y + 0.5 * kSigma) < tol || std::abs(ep.v.y - 0.8 * kSigma) < tol;
        CHECK(on_boundary);
    }
}

TEST_CASE("lobe hard cases: obstacles smaller than lambda and larger than the footprint",
          "[diffraction]") {
    // A plate of lambda / 10: tiny P_A, but everything finite.
    const double tiny = 0.05 * kLambda;
    check_sane(Lobe(
        build_aperture(test::facing_rectangle(-tiny, tiny, -tiny, tiny), beam_along({0, 0, 1}))));
    // A wall 1000 sigma wide with one edge through the footprint: the depth
    // cap counted from the footprint size still cuts it to sigma pieces.
    const Lobe wall(build_aperture(
        test::facing_rectangle(0.3 * kSigma, 1000 * kSigma, -1000 * kSigma, 1000 * kSigma),
        beam_along({0, 0, 1})));
    check_sane(wall);
    REQUIRE_FALSE(wall.empty());
    for (const EdgePiece& ep : wall.aperture().edges)
        CHECK(glm::length(ep.e) <= 1.0 * kSigma * (1 + 1e-9));
}

TEST_CASE("lobe hard cases: k e from 1e-2 to 1e7", "[diffraction]") {
    // Fix the geometry (a triangle of size ~1 m) and sweep the wavelength so
    // that k |e| spans 1e-2 .. 1e7, with sigma chosen so the footprint holds it.
    const glm::dvec3 a(-0.3, -0.2, 0), b(0.6, -0.1, 0), c(0.1, 0.5, 0);
    for (double ke = 1e-2; ke <= 1e7; ke *= 10) {
        INFO("k e ~ " << ke);
        const double wavelength = 2 * 3.14159265358979323846 * 0.9 / ke;
        ApertureSettings settings;
        settings.max_subdivision_depth = 2;  // keep the piece count bounded at 1e7
        const Lobe lobe(build_aperture(
            {{{a, c, b}, {}}}, beam_along({0, 0, 1}, glm::dvec3(0.0), wavelength, 0.5), settings));
        REQUIRE_FALSE(lobe.empty());
        check_sane(lobe);
    }
}

TEST_CASE("lobe hard cases: translation by 1e4 m and rotation leave the lobe unchanged",
          "[diffraction]") {
    auto tris = test::facing_rectangle(0.2 * kSigma, 1.5 * kSigma, -0.5 * kSigma, 0.8 * kSigma);
    const Lobe here(build_aperture(tris, beam_along({0, 0, 1})));
    // Rotate everything (geometry and beam) about a skew axis, then move it 1e4 m away.
    const double angle = 0.7;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    auto rotate = [&](const glm::dvec3& v) {
        return v * std::cos(angle) + glm::cross(axis, v) * std::sin(angle) +
               axis * glm::dot(axis, v) * (1 - std::cos(angle));
    };
    const glm::dvec3 shift(1e4, -3e3, 7e3);
    auto moved = tris;
    for (auto& t : moved) {
        for (auto& v : t.v)
            v = rotate(v) + shift;
        for (auto& n : t.neighbour_normal)
            if (n)
                n = rotate(*n);
    }
    const Lobe there(build_aperture(moved, beam_along(rotate({0, 0, 1}), shift)));
    CHECK(there.diffracted_ratio() == Approx(here.diffracted_ratio()).epsilon(1e-6));
    CHECK(there.intercepted_power() == Approx(here.intercepted_power()).epsilon(1e-6));
    // The frames differ by a rotation about d; compare at the same world direction.
    double max_g = 0, max_diff = 0;
    for (int i = 0; i < 200; ++i) {
        const double t = 0.031 * i, r = 0.002 + 0.15 * (i % 20) / 20.0;
        const glm::dvec2 xi(r * std::cos(t), r * std::sin(t));
        const glm::dvec3 w = here.to_world(xi);
        // The double reference: this is about the construction, not float rounding.
        const double g_here = lobe_density_xi(here.aperture(), xi),
                     g_there = lobe_density_xi(there.aperture(), there.to_xi(rotate(w)));
        max_g = std::max(max_g, g_here);
        max_diff = std::max(max_diff, std::abs(g_here - g_there));
    }
    INFO("max |g| " << max_g << ", max difference " << max_diff);
    CHECK(max_diff < 1e-6 * max_g);
}

TEST_CASE("lobe hard cases: reversing every edge leaves |psi|^2 unchanged", "[diffraction]") {
    const Aperture ap = build_aperture(
        test::facing_rectangle(0.2 * kSigma, 1.5 * kSigma, -0.5 * kSigma, 0.8 * kSigma),
        beam_along({0.05, -0.1, 1.0}));
    Aperture reversed = ap;
    for (EdgePiece& e : reversed.edges) {
        e.e = -e.e;
        std::swap(e.a, e.b);
    }
    for (const glm::dvec2 xi :
         {glm::dvec2(0.03, 0.01), glm::dvec2(-0.1, 0.2), glm::dvec2(0.0, -0.05)}) {
        const cdouble f = lobe_field(ap, xi), g = lobe_field(reversed, xi);
        CHECK(std::abs(f + g) < 1e-12 * std::abs(f));  // every wave flips sign
        CHECK(std::norm(g) == Approx(std::norm(f)).epsilon(1e-12));
    }
}

TEST_CASE("lobe hard cases: a face within 1e-9 of edge-on", "[diffraction]") {
    // Its slope |g| ~ 1e9 puts zeta' far beyond any float phase reduction;
    // the SIMD kernel must skip it rather than return NaN.
    for (double g : {1e3, 1e6, 1e9}) {
        INFO("slope " << g);
        auto steep =
            test::facing_rectangle(0.2 * kSigma, 1.5 * kSigma, -0.5 * kSigma, 0.8 * kSigma);
        test::tilt_by_slope(steep, g);
        auto scene =
            test::facing_rectangle(-1.5 * kSigma, -0.2 * kSigma, -0.5 * kSigma, 0.8 * kSigma);
        scene.insert(scene.end(), steep.begin(), steep.end());
        const Lobe lobe(build_aperture(scene, beam_along({0, 0, 1})));
        REQUIRE_FALSE(lobe.empty());
        std::size_t steep_edges = 0;
        for (const EdgePiece& e : lobe.aperture().edges)
            steep_edges += glm::length(e.g) > 0.5 * g;
        CHECK(steep_edges > 0);  // the steep face is in the lobe
        check_sane(lobe);
    }
}

TEST_CASE("lobe hard cases: continuous across the series / closed-form switch", "[diffraction]") {
    // (cos(x/2) - sinc(x/2)) / x switches from its series to the closed form
    // at |x| = 2, in the double reference and in the float SIMD kernel: both
    // sides of the switch must agree with the neighbouring values.
    for (double zy : {0.3, 2.0, 40.0}) {
        for (double sign : {-1.0, 1.0}) {
            const double below = sign * (2.0 - 1e-9), above = sign * (2.0 + 1e-9);
            const MaskedAlphas a = masked_alphas(below, zy), b = masked_alphas(above, zy);
            CHECK(std::abs(a.alpha1 - b.alpha1) <= 1e-8 * std::abs(a.alpha1));
            CHECK(std::abs(a.alpha2 - b.alpha2) <= 1e-8 * std::abs(a.alpha2));
        }
    }
    // The SIMD kernel on one edge whose zeta_x crosses 2 as xi moves.
    EdgePiece e;
    e.e = {1e-6, 0.0};
    e.a = 1.0;
    e.b = 0.4;
    e.mask_length = 1e-6;
    const double k = 2 * 3.14159265358979323846 / kLambda;
    const LobeSimd simd({e}, k);
    const double xi_switch = 2.0 / (k * 1e-6);  // zeta_x = k e_x xi_x = 2
    const cdouble f0 = simd.field({xi_switch * (1 - 1e-6), 0.01}),
                  f1 = simd.field({xi_switch * (1 + 1e-6), 0.01});
    CHECK(std::abs(f0 - f1) <= 1e-5 * std::abs(f0));
}
