// Edge connections (render/edge_connection.h): the scene's diffracting
// edges, the entries a shadowed point gets, and the proposal's sampler
// against its own density (integrated over the sphere by adaptive
// quadrature, independent of the sampler).
#include <catch2/catch.hpp>

#include <cmath>

#include "fsdiff/render.h"
#include "render/edge_connection.h"
#include "tests/support/chi2.h"
#include "tests/support/scene_builder.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

// A 20 x 15 x 10 m building (x in [-10, 10], y in [0, 15], z in [-5, 5])
// that diffracts, and a point light in front of it at 10 m height.
std::shared_ptr<Scene> building() {
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(-10, 0, -5), vec3(10, 15, 5), wall);
    b.point_light(vec3(0, 10, -40), Spectrum(1.0f));
    return b.build();
}

// A beam so wide (sigma = 1 lambda at lambda = 1 m) that the proposal's
// Cauchy along the edge is a few degrees wide: the quadrature resolves it.
ConnectionBeam broad_beam() {
    return {kTwoPiD / 1.0, 1.0, 3.0};
}

}  // namespace

TEST_CASE("edge connections: a box has its 12 edges once, each with two faces",
          "[render][diffraction]") {
    const auto scene = building();
    const auto& edges = scene->data().diffracting_edges;
    REQUIRE(edges.size() == 12);
    for (const DiffractingEdge& e : edges) {
        CHECK(e.faces == 2);
        CHECK(e.length > 9.9);
        // The in-face directions point into the faces, perpendicular to the
        // edge, and the box is convex there.
        for (int f = 0; f < 2; ++f) {
            CHECK(std::abs(glm::dot(e.face[f].m, e.u)) < 1e-9);
            CHECK(std::abs(glm::dot(e.face[f].m, e.face[f].n)) < 1e-9);
        }
        CHECK(glm::dot(e.face[0].m, e.face[1].n) < 0.0);
    }
}

TEST_CASE("edge connections: a point in the shadow gets the edges it sees lit, a lit one none",
          "[render][diffraction]") {
    const auto scene = building();
    RayCounters rays;
    EdgeConnection c;
    // Behind the building, beside it: the front-left vertical edge
    // (-10, y, -5) is seen from here and from the light.
    c.prepare(scene->data(), broad_beam(), vec3(-14, 1.5f, 17), rays);
    CHECK(c.size() >= 1);
    CHECK(rays.shadow > 0);
    // Straight behind it, below the roof: every path needs two diffractions
    // (over the roof's front and back edges, or around two corners), so no
    // single edge connects the point and the light.
    EdgeConnection behind;
    behind.prepare(scene->data(), broad_beam(), vec3(0, 1.5f, 30), rays);
    CHECK(behind.empty());
    vec3 w;
    float pdf = 0;
    behind.set_point(scene->data(), vec3(0, 1.5f, 30));
    CHECK_FALSE(behind.sample(0.5, {0.5, 0.5}, w, pdf));
    // In the open, seeing the light: no entries (its light beside the
    // direct light is left to the cell's own directions), though edges
    // connect it; with the seen light kept, they are listed.
    EdgeConnection lit, kept;
    lit.prepare(scene->data(), broad_beam(), vec3(-30, 1.5f, 0), rays);
    CHECK(lit.empty());
    kept.prepare(scene->data(), broad_beam(), vec3(-30, 1.5f, 0), rays, false);
    CHECK_FALSE(kept.empty());
}

namespace {

// The density pdf() at c's point is integrated over the sphere by adaptive
// quadrature (independent of the sampler): it must integrate to 1 (the
// solid-angle Jacobian s^2 / |n . w| and the truncations' normalisation),
// and the means of smooth functions of the direction under sample() must
// equal their integrals against pdf(). (A cell-by-cell chi-square is not
// used: the density is discontinuous at the edge's ends and at h = 0, and
// a cell whose sliver of support falls between all quadrature nodes reads
// as 0 while samples land there.)
void check_density(const EdgeConnection& c) {
    const auto density = [&](const vec3& w) { return static_cast<double>(c.pdf(w)); };
    const double integral = integrate_sphere(density, 128, 256);
    INFO(c.size() << " entries, integral of pdf " << integral);
    // Quadrature of a density with edges: measured within 0.05 %.
    CHECK(std::abs(integral - 1.0) < 3e-3);
    const std::function<double(const vec3&)> tests[] = {
        [](const vec3& w) { return sqr(1.0 + static_cast<double>(w.y)); },
        [](const vec3& w) { return std::exp(2.0 * static_cast<double>(w.x + w.z)); },
    };
    for (const auto& h : tests) {
        const double expected =
            integrate_sphere([&](const vec3& w) { return h(w) * density(w); }, 128, 256);
        RunningStats mean;
        for (int i = 0; i < 100000; ++i) {
            Rng rng(11, static_cast<std::uint64_t>(i));
            vec3 w;
            float pdf = 0;
            const double u0 = rng.uniform_double();
            const glm::dvec2 u(rng.uniform_double(), rng.uniform_double());
            const bool ok = c.sample(u0, u, w, pdf);
            if (ok) {
                CHECK(std::abs(static_cast<double>(pdf) / density(w) - 1.0) < 1e-5);
            }
            mean.add(ok ? h(w) : 0.0);
        }
        INFO("mean " << mean.mean() << " +- " << mean.std_error() << ", integral " << expected);
        CHECK(std::abs(mean.mean() - expected) < 4.0 * mean.std_error() + 3e-3 * expected);
    }
}

}  // namespace

TEST_CASE("edge connections: sample() draws directions with density pdf()",
          "[stat][render][diffraction]") {
    const auto scene = building();
    // Lit points (their entries kept), and one in the shadow 2.3 m from its
    // boundary, where the front-left edge's entry has a forward component
    // (b* = r_xe sin(deflection) ~ 2.3 m < R_f = 3 m).
    const vec3 points[] = {vec3(-30, 1.5f, 0), vec3(30, 1.5f, -2), vec3(-25, 3, 2),
                           vec3(-14, 1.5f, 17)};
    for (const vec3& x : points) {
        RayCounters rays;
        EdgeConnection c;
        c.prepare(scene->data(), broad_beam(), x, rays, /*skip_seen_lights=*/false);
        REQUIRE_FALSE(c.empty());
        c.set_point(scene->data(), x);
        INFO("point " << x.x << ", " << x.y << ", " << x.z);
        check_density(c);
    }
}

TEST_CASE("edge connections: pairs behind a building, and their relays' density",
          "[stat][render][diffraction]") {
    const auto scene = building();
    // Straight behind the building no edge connects at first order; over
    // the roof and round both sides, pairs of edges do (and below it: the
    // building floats).
    const vec3 x0(0, 1.5f, 20);
    RayCounters rays;
    EdgeConnection c;
    c.prepare(scene->data(), broad_beam(), x0, rays, true, /*pairs=*/false);
    CHECK(c.empty());
    c.prepare(scene->data(), broad_beam(), x0, rays, true, /*pairs=*/true);
    INFO(c.pairs() << " pairs of " << c.size() << " entries");
    CHECK(c.pairs() >= 3);
    CHECK(c.pairs() == c.size());
    // A point with a first-order entry gets no pairs.
    EdgeConnection side;
    side.prepare(scene->data(), broad_beam(), vec3(-14, 1.5f, 17), rays, true, true);
    CHECK_FALSE(side.empty());
    CHECK_FALSE(side.has_pairs());
    // A lobe of the cell's beam on the back wall 2 m below its top edge: the
    // relays towards the front-top edge, from an exit point just above the
    // back-top edge. Their density: as any proposal's.
    const vec3 p(0.5f, 13, 5);
    EdgeConnection relays;
    c.relays(p, 4.0, glm::normalize(p - x0), relays);
    REQUIRE_FALSE(relays.empty());
    const vec3 exit(0.4f, 15.2f, 5.05f);
    relays.set_point(scene->data(), exit);
    check_density(relays);
    // Far from every pair's first edge, none.
    c.relays(vec3(0, 7.5f, 5), 2.0, glm::normalize(vec3(0, 7.5f, 5) - x0), relays);
    CHECK(relays.empty());
}
