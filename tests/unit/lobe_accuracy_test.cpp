// The closed-form lobe (sum of masked edge waves) against the exact
// Fraunhofer integral of the Gaussian beam over the obstacle
// (tests/support/fraunhofer_reference.h, closed form for rectangles), at
// sigma = 25 lambda: energy-weighted relative error outside the central peak.
#include <catch2/catch.hpp>

#include <map>
#include <utility>

#include "diffraction/aperture.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/fraunhofer_reference.h"
#include "tests/support/lobe_configurations.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9, kSigma = 25 * kLambda;

// The beam of the lobe tests: along +z, lambda = 500 nm, sigma = 25 lambda.
Beam test_beam() {
    return test::lobe_test_beam(25);
}

// sum |I_lobe - I_exact| / sum I_exact over an n x n grid of xi in
// [-0.3, 0.3]^2 with |xi| > 0.05 (outside the central peak, whose half width
// is ~1 / (k sigma) = 0.006). `exact` takes xi in world (x, y) axes.
template <typename Exact>
double lobe_error(const std::vector<FootprintTriangle>& tris, const Exact& exact,
                  double max_edge_over_sigma, int n_grid = 200, std::size_t* edges = nullptr,
                  double footprint_sigmas = 3.0, double crease_slope_tolerance = 0.02) {
    ApertureSettings settings;
    settings.max_edge_over_sigma = max_edge_over_sigma;
    settings.footprint_sigmas = footprint_sigmas;
    settings.crease_slope_tolerance = crease_slope_tolerance;
    const Aperture ap = build_aperture(tris, test_beam(), settings);
    if (edges)
        *edges = ap.edges.size();
    double diff = 0, total = 0;
    for (int i = 0; i < n_grid; ++i)
        for (int j = 0; j < n_grid; ++j) {
            const glm::dvec2 xi(-0.3 + (i + 0.5) * 0.6 / n_grid, -0.3 + (j + 0.5) * 0.6 / n_grid);
            if (glm::length(xi) < 0.05)
                continue;
            // The lobe is in its (t, b) frame; here t, b are the world x, y up to signs.
            const glm::dvec2 xi_world = xi.x * glm::dvec2(ap.t) + xi.y * glm::dvec2(ap.b);
            const double e = std::norm(exact(xi_world));
            diff += std::abs(std::norm(lobe_field(ap, xi)) - e);
            total += e;
        }
    return diff / total;
}

}  // namespace

TEST_CASE("lobe vs exact Fraunhofer integral: rectangles at sigma = 25 lambda", "[diffraction]") {
    struct Rect {
        const char* name;
        double x0, x1, y0, y1;  // in sigma
    };
    const Rect rects[] = {{"square plate 1.4 x 1.4 sigma, centred", -0.7, 0.7, -0.7, 0.7},
                          {"rectangle 1.4 x 1.3 sigma, offset", 0.3, 1.7, -0.6, 0.7}};
    for (const Rect& r : rects) {
        SECTION(r.name) {
            const double x0 = r.x0 * kSigma, x1 = r.x1 * kSigma, y0 = r.y0 * kSigma,
                         y1 = r.y1 * kSigma;
            const auto exact = [&](glm::dvec2 xi) {
                return test::psi_rectangle(x0, x1, y0, y1, 0.0, 2 * M_PI / kLambda, kSigma, xi);
            };
            // The table in docs/DIFFRACTION.md; the error shrinks with subdivision
            // towards the term S2.9 drops (~3-4 %).
            double previous = 1.0;
            for (double max_edge : {4.0, 1.0, 0.5, 0.25}) {
                std::size_t edges = 0;
                const double e = lobe_error(test::facing_rectangle(x0, x1, y0, y1), exact, max_edge,
                                            200, &edges);
                INFO("edges <= " << max_edge << " sigma: " << edges << " edges, error " << 100 * e
                                 << " %");
                CHECK(e < previous);
                previous = e;
                if (max_edge <= 0.5)
                    CHECK(e <= 0.05);
            }
        }
    }
}

TEST_CASE("lobe vs exact Fraunhofer integral: a slit in a screen", "[diffraction]") {
    // Two plates far larger than the footprint leave a slit of width 0.8 sigma
    // along y through the beam centre: only the two slit edges are in the footprint.
    const double w = 0.8 * kSigma, big = 20 * kSigma;
    auto screen = test::facing_rectangle(-big, -w / 2, -big, big);
    const auto right = test::facing_rectangle(w / 2, big, -big, big);
    screen.insert(screen.end(), right.begin(), right.end());
    const auto exact = [&](glm::dvec2 xi) {
        const double k = 2 * M_PI / kLambda;
        return test::psi_rectangle(-big, -w / 2, -big, big, 0.0, k, kSigma, xi) +
               test::psi_rectangle(w / 2, big, -big, big, 0.0, k, kSigma, xi);
    };
    // The slit's edges cross the whole footprint. Cut at R_f = 3 sigma, where
    // the beam amplitude is still e^(-9/4) = 0.1 of its peak, they would end
    // abruptly and cost ~4 %; edges reach R_f + sigma (aperture.cpp), and
    // the error is that of R_f = 4 sigma, the PLA's at these pieces.
    std::size_t edges = 0;
    const double coarse = lobe_error(screen, exact, 0.5, 200, &edges, 3.0);
    INFO("R_f = 3 sigma, edges <= sigma/2: " << edges << " edges, error " << 100 * coarse << " %");
    CHECK(edges > 0);
    CHECK(coarse <= 0.03);
    const double wide = lobe_error(screen, exact, 0.5, 200, &edges, 4.0);
    INFO("R_f = 4 sigma, edges <= sigma/2: " << edges << " edges, error " << 100 * wide << " %");
    CHECK(wide <= 0.03);
}

TEST_CASE("lobe vs exact Fraunhofer integral: a triangle", "[diffraction]") {
    const glm::dvec3 a(-0.6 * kSigma, -0.5 * kSigma, 0), b(0.9 * kSigma, -0.2 * kSigma, 0),
        c(0.1 * kSigma, 0.8 * kSigma, 0);
    // Clockwise seen from +z, i.e. facing the beam.
    const std::vector<FootprintTriangle> tri = {{{a, c, b}, {}}};
    test::ReferenceTriangle rt;
    rt.v[0] = a;
    rt.v[1] = c;
    rt.v[2] = b;
    const auto ref =
        test::make_reference_aperture({rt}, glm::dvec3(0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0),
                                      glm::dvec3(0, 1, 0), kLambda, kSigma);
    const auto exact = [&](glm::dvec2 xi) { return test::psi(ref, xi); };
    for (double max_edge : {1.0, 0.5}) {
        std::size_t edges = 0;
        const double e = lobe_error(tri, exact, max_edge, 80, &edges);
        INFO("edges <= " << max_edge << " sigma: " << edges << " edges, error " << 100 * e << " %");
        if (max_edge <= 0.5)
            CHECK(e <= 0.05);
        else
            CHECK(e <= 0.10);
    }
}

TEST_CASE("lobe vs exact Fraunhofer integral: a plate tilted by 60 degrees", "[diffraction]") {
    // The offset rectangle above, tilted by 60 degrees about the x axis so that
    // its projection is the same: points (x, c cos 60, c sin 60 + z0), c in
    // [-1.2, 1.4] sigma. Depth z = z0 + g.q with g = (0, tan 60): the depth
    // phase k c(xi) z (edge_wave.h) varies by up to ~60 rad across the plate
    // at |xi| = 0.3, and the exact pattern is exp(i k c z0) psi_flat(xi - c g).
    const double theta = M_PI / 3, z0 = 0.4 * kSigma;
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, c0 = -1.2 * kSigma, c1 = 1.4 * kSigma;
    auto at = [&](double x, double c) {
        return glm::dvec3(x, c * std::cos(theta), c * std::sin(theta) + z0);
    };
    const glm::dvec3 a = at(x0, c0), b = at(x1, c0), c = at(x1, c1), d = at(x0, c1);
    const glm::dvec3 n = glm::cross(c - a, d - a);  // of the triangle (a, c, d)... facing -z?
    REQUIRE(n.z > 0.0);  // (a, c, d) is counter-clockwise seen from +z: use (a, d, c)
    const glm::dvec3 front = -n;
    const std::vector<FootprintTriangle> plate = {{{a, d, c}, {std::nullopt, std::nullopt, front}},
                                                  {{a, c, b}, {front, std::nullopt, std::nullopt}}};
    const double k = 2 * M_PI / kLambda;
    const double y0 = c0 * std::cos(theta), y1 = c1 * std::cos(theta);
    const glm::dvec2 g(0.0, std::tan(theta));
    const auto exact = [&](glm::dvec2 xi) {
        const double cf = test::depth_phase_factor(xi);
        return std::polar(1.0, k * cf * z0) *
               test::psi_rectangle(x0, x1, y0, y1, 0.0, k, kSigma, xi - cf * g);
    };
    // The flat plate's pattern is a poor prediction here: the test sees the depth.
    const double flat_error = lobe_error(test::facing_rectangle(x0, x1, y0, y1), exact, 0.5, 200);
    INFO("the untilted plate against the tilted one: " << 100 * flat_error << " %");
    CHECK(flat_error > 0.10);
    std::size_t edges = 0;
    double previous = 1.0;
    for (double max_edge : {1.0, 0.5, 0.25}) {
        const double e = lobe_error(plate, exact, max_edge, 200, &edges);
        INFO("edges <= " << max_edge << " sigma: " << edges << " edges, error " << 100 * e << " %");
        CHECK(e < previous);
        previous = e;
        if (max_edge <= 0.5)
            CHECK(e <= 0.05);
    }
}

TEST_CASE("lobe vs exact Fraunhofer integral: a bent plate (a crease between front faces)",
          "[diffraction]") {
    // Two faces meeting at y = 0.05 sigma (projected), sloped by -40 and +50
    // degrees: the crease between them carries a wave from each face.
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, ym = 0.05 * kSigma;
    const double ya = -0.6 * kSigma, yb = 0.7 * kSigma;
    const double ga = -std::tan(40 * M_PI / 180), gb = std::tan(50 * M_PI / 180);
    auto at = [&](double x, double y) {
        const double z = y < ym ? ga * (y - ym) : gb * (y - ym);
        return glm::dvec3(x, y, z);
    };
    const glm::dvec3 a = at(x0, ya), b = at(x1, ya), c = at(x1, ym), d = at(x0, ym), e = at(x1, yb),
                     f = at(x0, yb);
    const glm::dvec3 na = glm::cross(c - a, d - a), nb = glm::cross(e - d, f - d);
    REQUIRE(na.z > 0.0);
    REQUIRE(nb.z > 0.0);  // counter-clockwise from +z: the faces are (a, d, c), (d, f, e), ...
    // Lower face a b c d, upper face d c e f, both listed clockwise from +z (facing -z).
    const std::vector<FootprintTriangle> bent = {
        {{a, d, c}, {std::nullopt, -nb, -na}},  // edge d -> c is the crease
        {{a, c, b}, {-na, std::nullopt, std::nullopt}},
        {{d, f, e}, {std::nullopt, std::nullopt, -nb}},
        {{d, e, c}, {-nb, std::nullopt, -na}}};  // edge c -> d is the crease
    std::vector<test::ReferenceTriangle> ref_tris;
    for (const FootprintTriangle& t : bent) {
        test::ReferenceTriangle rt;
        for (int i = 0; i < 3; ++i)
            rt.v[i] = t.v[i];
        ref_tris.push_back(rt);
    }
    const auto ref =
        test::make_reference_aperture(ref_tris, glm::dvec3(0), glm::dvec3(0, 0, 1),
                                      glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), kLambda, kSigma);
    REQUIRE(ref.triangles.size() == 4);
    const auto exact = [&](glm::dvec2 xi) { return test::psi(ref, xi); };
    std::size_t with_crease = 0, without_crease = 0;
    const double err = lobe_error(bent, exact, 0.5, 60, &with_crease);
    const double dropped = lobe_error(bent, exact, 0.5, 60, &without_crease, 3.0, 1e300);
    INFO("with the crease: " << with_crease << " edges, error " << 100 * err << " %; without: "
                             << without_crease << " edges, error " << 100 * dropped << " %");
    CHECK(with_crease > without_crease);
    CHECK(err <= 0.05);
    CHECK(dropped > 1.5 * err);
}

TEST_CASE("lobe vs exact Fraunhofer integral: the mesh's tessellation does not change the lobe",
          "[diffraction]") {
    // The offset rectangle as 1, 4 x 4 and 8 x 8 quads: the mask belongs to
    // each straight edge as a whole (aperture.cpp, chain_mask_lengths), so
    // the lobe must not depend on how the mesh cuts its edges.
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, y0 = -0.6 * kSigma, y1 = 0.7 * kSigma;
    const auto exact = [&](glm::dvec2 xi) {
        return test::psi_rectangle(x0, x1, y0, y1, 0.0, 2 * M_PI / kLambda, kSigma, xi);
    };
    const double single = lobe_error(test::facing_grid(1, x0, x1, y0, y1), exact, 0.25, 120);
    ApertureSettings settings;
    settings.max_edge_over_sigma = 0.25;
    const Aperture one =
        build_aperture(test::facing_grid(1, x0, x1, y0, y1), test_beam(), settings);
    for (int n : {4, 8}) {
        const double e = lobe_error(test::facing_grid(n, x0, x1, y0, y1), exact, 0.25, 120);
        INFO(n << " x " << n << " quads: error " << 100 * e << " % (one quad: " << 100 * single
               << " %)");
        CHECK(std::abs(e - single) < 0.003);
        // The mesh's collinear outline edges are joined before they are cut
        // (aperture.cpp, add_edges): the same pieces as the single quad, so
        // the same field to rounding.
        const Aperture meshed =
            build_aperture(test::facing_grid(n, x0, x1, y0, y1), test_beam(), settings);
        CHECK(meshed.edges.size() == one.edges.size());
        for (const glm::dvec2 xi : {glm::dvec2(0.06, 0.01), glm::dvec2(-0.1, 0.2)})
            CHECK(std::abs(lobe_field(meshed, xi) - lobe_field(one, xi)) <
                  1e-9 * std::abs(lobe_field(one, xi)));
    }
}

TEST_CASE("lobe vs exact Fraunhofer integral: a star-shaped hole in a screen", "[diffraction]") {
    // The hole of scenes/star_aperture.gltf: 5 points, outer radius 2.4
    // sigma, inner radius 0.96 sigma (30 and 12 um at 500 nm), in a screen
    // reaching 5 sigma (beyond R_f + sigma); the beam point on the screen
    // between two points of the star, 1.6 sigma from its centre. Outside the
    // central peak the screen's field is minus the hole's (Babinet: the
    // unobstructed beam's transform is e^-61 of its peak at |xi| = 0.05), so
    // the reference integrates the star itself.
    const int points = 5;
    const double r_out = 2.4 * kSigma, r_in = 0.96 * kSigma, r_screen = 5 * kSigma;
    std::vector<glm::dvec3> star, rim;
    for (int i = 0; i < 2 * points; ++i) {
        const double angle = M_PI / 2 + M_PI * i / points;
        const double r = i % 2 == 0 ? r_out : r_in;
        star.emplace_back(r * std::cos(angle), r * std::sin(angle), 0);
        rim.emplace_back(r_screen * std::cos(angle), r_screen * std::sin(angle), 0);
    }
    const glm::dvec3 p(1.6 * kSigma * std::cos(M_PI / 2 + M_PI / points),
                       1.6 * kSigma * std::sin(M_PI / 2 + M_PI / points), 0);
    // The screen between the star and the rim, quad k = (s_k, s_k+1, r_k+1, r_k)
    // as two triangles, both with normal -z (facing the beam); the star's
    // edges and the rim are boundaries, the rest is shared.
    const glm::dvec3 n(0, 0, -1);
    std::vector<FootprintTriangle> screen;
    const int m = 2 * points;
    for (int k = 0; k < m; ++k) {
        const auto i = static_cast<std::size_t>(k), i1 = static_cast<std::size_t>((k + 1) % m);
        // Edges s_k -> s_k+1 (the star), s_k+1 -> r_k+1 (the next quad), r_k+1 -> s_k.
        screen.push_back({{star[i], star[i1], rim[i1]}, {std::nullopt, n, n}});
        // Edges s_k -> r_k+1, r_k+1 -> r_k (the rim), r_k -> s_k (the previous quad).
        screen.push_back({{star[i], rim[i1], rim[i]}, {n, std::nullopt, n}});
    }
    for (auto& t : screen)
        for (auto& v : t.v)
            v -= p;  // the beam point at the origin, as test_beam() expects
    std::vector<test::ReferenceTriangle> hole;
    for (int k = 0; k < m; ++k) {
        test::ReferenceTriangle t;
        t.v[0] = -p;
        t.v[1] = star[static_cast<std::size_t>((k + 1) % m)] - p;
        t.v[2] = star[static_cast<std::size_t>(k)] - p;  // facing the beam, as the screen
        hole.push_back(t);
    }
    const auto ref =
        test::make_reference_aperture(hole, glm::dvec3(0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0),
                                      glm::dvec3(0, 1, 0), kLambda, kSigma);
    REQUIRE(ref.triangles.size() == hole.size());
    test::QuadratureOptions fast;
    fast.order = 12;
    fast.coarse_order = 8;
    // Order 12 is within 0.04 % of order 24 here; both settings below ask
    // for the same directions, so each is integrated once.
    std::map<std::pair<double, double>, cdouble> known;
    const auto exact = [&](glm::dvec2 xi) {
        const auto key = std::make_pair(xi.x, xi.y);
        const auto it = known.find(key);
        return it != known.end() ? it->second : known[key] = test::psi(ref, xi, fast);
    };
    std::size_t edges = 0, fine_edges = 0;
    const double e = lobe_error(screen, exact, 0.5, 48, &edges);
    const double fine = lobe_error(screen, exact, 0.25, 48, &fine_edges);
    INFO("edges <= sigma/2: " << edges << " edges, error " << 100 * e << " %; <= sigma/4: "
                              << fine_edges << " edges, " << 100 * fine << " %");
    CHECK(edges >= 10);
    CHECK(e <= 0.05);
    CHECK(fine < e);
}
