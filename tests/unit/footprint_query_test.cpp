// The footprint query through Embree (src/geometry/footprint_query.h)
// against brute force: the same triangles for random capsules and balls, disabled
// meshes ignored, far from the origin too; and the cheap skip when no
// silhouette candidate edge meets the ball.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "core/rng.h"
#include "diffraction/aperture.h"
#include "geometry/footprint_query.h"
#include "geometry/triangle_distance.h"

using namespace fsdiff;

namespace {

// An n x n grid of quads on [x0, x0 + size]^2 at height z, welded vertices.
Mesh grid(const char* name, vec3 origin, float size, int n) {
    Mesh m;
    m.name = name;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.positions.push_back(origin + vec3(size * i / n, size * j / n, 0.0f));
    auto id = [&](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

// A cube as an exporter writes it: 4 vertices per face, 24 in all (unwelded).
Mesh cube(vec3 c, float h) {
    Mesh m;
    m.name = "cube";
    const vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (float s : {-1.0f, 1.0f}) {
            const vec3 n = s * axes[a], u = axes[(a + 1) % 3], v = s * axes[(a + 2) % 3];
            const auto base = static_cast<unsigned>(m.positions.size());
            for (auto [du, dv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
                m.positions.push_back(c + h * (n + float(du) * u + float(dv) * v));
            m.triangles.push_back({base, base + 1, base + 2});
            m.triangles.push_back({base, base + 2, base + 3});
        }
    return m;
}

glm::dvec3 d3(const vec3& v) {
    return {v.x, v.y, v.z};
}

// Brute force: is edge (a, b) of mesh m shared, by position, with another
// triangle of m that is coplanar with triangle t? Then it is no candidate.
bool brute_candidate(const Mesh& m, std::size_t t, int i) {
    const vec3 a = m.positions[m.triangles[t][i]], b = m.positions[m.triangles[t][(i + 1) % 3]];
    const vec3 n = glm::normalize(m.area_normal(t));
    int sharing = 0;
    bool coplanar = false;
    for (std::size_t o = 0; o < m.triangles.size(); ++o) {
        if (o == t)
            continue;
        for (int k = 0; k < 3; ++k) {
            const vec3 c = m.positions[m.triangles[o][k]],
                       d = m.positions[m.triangles[o][(k + 1) % 3]];
            if ((c == a && d == b) || (c == b && d == a)) {
                ++sharing;
                coplanar = glm::dot(n, glm::normalize(m.area_normal(o))) > std::cos(1e-3f);
            }
        }
    }
    return sharing != 1 || !coplanar;
}

}  // namespace

TEST_CASE("footprint query: Embree finds what brute force finds", "[geometry]") {
    std::vector<Mesh> meshes = {grid("plate", {0, 0, 0}, 1.0f, 8), cube({2.0f, 0.0f, 0.0f}, 0.15f),
                                grid("far plate", {1e5f, 0.0f, 0.0f}, 0.5f, 2),
                                grid("disabled plate", {0, 0, 0.05f}, 1.0f, 2)};
    const std::vector<bool> enabled = {true, true, true, false};
    EmbreeScene scene;
    scene.build(meshes);
    const FootprintQuery query(scene, meshes, enabled);
    // The candidate classification against brute force.
    for (unsigned m = 0; m < 3; ++m)
        for (std::size_t t = 0; t < meshes[m].triangles.size(); ++t)
            for (int i = 0; i < 3; ++i)
                CHECK(bool((query.candidate_edges(m, unsigned(t)) >> i) & 1u) ==
                      brute_candidate(meshes[m], t, i));

    Rng rng(21, 3);
    const glm::dvec3 centres[] = {{0.5, 0.5, 0.0}, {2.0, 0.0, 0.0}, {1e5 + 0.25, 0.25, 0.0}};
    int with_lobe = 0, skipped = 0;
    for (int n = 0; n < 600; ++n) {
        const glm::dvec3 c =
            centres[n % 3] + glm::dvec3(rng.uniform_double() - 0.5, rng.uniform_double() - 0.5,
                                        0.2 * (rng.uniform_double() - 0.5));
        const double r = 0.005 + 0.3 * rng.uniform_double();
        // A random axis direction and capsule half-length (0: the ball).
        const double ct = 2 * rng.uniform_double() - 1, ph = 6.283185307 * rng.uniform_double();
        const glm::dvec3 dir(std::sqrt(1 - ct * ct) * std::cos(ph),
                             std::sqrt(1 - ct * ct) * std::sin(ph), ct);
        const double h = (n % 4 == 0) ? 0.0 : 0.4 * rng.uniform_double();
        const glm::dvec3 s0 = c - h * dir, s1 = c + h * dir;
        std::set<std::pair<unsigned, unsigned>> expected;
        bool expected_candidate = false;
        for (unsigned m = 0; m < meshes.size(); ++m) {
            if (!enabled[m])
                continue;
            for (std::size_t t = 0; t < meshes[m].triangles.size(); ++t) {
                const auto& tri = meshes[m].triangles[t];
                const glm::dvec3 a = d3(meshes[m].positions[tri.x]),
                                 b = d3(meshes[m].positions[tri.y]),
                                 cc = d3(meshes[m].positions[tri.z]);
                if (squared_distance_segment_triangle(s0, s1, a, b, cc) > r * r)
                    continue;
                expected.insert({m, unsigned(t)});
                const glm::dvec3 v[3] = {a, b, cc};
                for (int i = 0; i < 3; ++i)
                    if (brute_candidate(meshes[m], t, i) &&
                        squared_distance_segments(s0, s1, v[i], v[(i + 1) % 3]) <= r * r)
                        expected_candidate = true;
            }
        }
        FootprintGather g;
        const bool lobe = query.gather(c, dir, r, h, g);
        CHECK(lobe == expected_candidate);
        if (!lobe) {
            CHECK(g.triangles.empty());
            ++skipped;
            continue;
        }
        ++with_lobe;
        std::set<std::pair<unsigned, unsigned>> got;
        for (const FootprintHit& hit : g.hits)
            got.insert({hit.mesh, hit.triangle});
        CHECK(got == expected);
        CHECK(g.hits.size() == got.size());  // each triangle once
        CHECK(g.triangles.size() == g.hits.size());
    }
    INFO(with_lobe << " balls with a lobe, " << skipped << " skipped");
    CHECK(with_lobe > 100);
    CHECK(skipped > 20);
}

TEST_CASE("footprint query: a footprint inside a flat wall is skipped, one at its edge is not",
          "[geometry]") {
    std::vector<Mesh> meshes = {grid("wall", {0, 0, 0}, 10.0f, 32)};
    EmbreeScene scene;
    scene.build(meshes);
    const FootprintQuery query(scene, meshes, {true});
    FootprintGather g;
    // Inside: many coplanar triangles, no candidate edge.
    const glm::dvec3 down(0, 0, -1);
    CHECK_FALSE(query.gather({5.1, 4.9, 0.3}, down, 0.5, 1.5, g));
    CHECK(g.triangles.empty());
    // At the border: the wall's boundary edge is in the ball.
    REQUIRE(query.gather({0.2, 5.0, 0.3}, down, 0.5, 1.5, g));
    CHECK_FALSE(g.triangles.empty());
    for (const auto& t : g.triangles) {
        int boundary = 0;
        for (const auto& n : t.neighbour_normal)
            boundary += !n.has_value();
        CHECK(boundary <= 2);
    }
    // Nothing at all near the ball.
    CHECK_FALSE(query.gather({50.0, 50.0, 3.0}, down, 0.5, 1.5, g));
    // A capsule that stops short of the wall: nothing.
    CHECK_FALSE(query.gather({0.2, 5.0, 2.1}, down, 0.5, 1.5, g));
    CHECK(g.triangles.empty());
}

TEST_CASE("footprint query: an inclined half plane is gathered over the whole projected disc",
          "[geometry]") {
    // A half plane inclined by 60 degrees to the beam, finely tessellated:
    // the capsule gathers everything whose projection meets the disc, so the
    // aperture equals that of all triangles; the specification's ball
    // B(p, R_f) (docs/ALGORITHM.md section 3) reaches only R_f cos 60 in projection and loses
    // power.
    const double sigma = 1.0, lambda = sigma / 25, rf = 3 * sigma;
    const float c60 = 0.5f, s60 = 0.8660254f;
    Mesh plane;
    plane.name = "inclined half plane";
    const int n = 60;
    const float x0 = 0.2f, x1 = 12.0f, y0 = -12.0f, y1 = 12.0f;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
            plane.positions.push_back(vec3(x, y * c60, y * s60));
        }
    auto id = [&](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // Facing -z (the beam travels along +z): clockwise seen from +z.
            plane.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
            plane.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
        }
    REQUIRE(plane.area_normal(0).z < 0.0f);
    std::vector<Mesh> meshes = {plane};
    EmbreeScene scene;
    scene.build(meshes);
    const FootprintQuery query(scene, meshes, {true});
    diffraction::Beam beam;
    beam.p = glm::dvec3(0.0);
    beam.d = glm::dvec3(0, 0, 1);
    beam.wavelength_m = lambda;
    beam.sigma_m = sigma;
    auto power = [&](double half_length) {
        FootprintGather g;
        REQUIRE(query.gather(beam.p, beam.d, rf, half_length, g));
        return diffraction::build_aperture(g.triangles, beam).power;
    };
    FootprintGather all;
    REQUIRE(query.gather(beam.p, beam.d, rf, 100.0, all));
    const double p_all = diffraction::build_aperture(all.triangles, beam).power;
    const double p_capsule = power(kFootprintDepthRadii * rf), p_ball = power(0.0);
    INFO("P_A: all " << p_all << ", capsule " << p_capsule << ", ball " << p_ball);
    CHECK(p_capsule == Approx(p_all).epsilon(1e-9));
    CHECK(p_ball < 0.95 * p_all);
}
