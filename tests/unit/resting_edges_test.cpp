// Edges resting on another surface do not diffract (geometry/resting_edges.h):
// a box standing on a ground quad, the same box lifted off it, and two
// blocks wall to wall.
#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "render/diffraction_vertex.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

// A 2 m cube of a diffracting material with its bottom at height `lift`
// over a 20 m ground quad at y = 0 (not diffracting).
std::shared_ptr<Scene> cube_over_ground(float lift) {
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(wall);
    const int ground = b.material(make_lambert(Spectrum(0.3f)));
    b.box_solid(vec3(-1, lift, -1), vec3(1, lift + 2, 1), wall);
    b.quad(vec3(-10, 0, 10), vec3(20, 0, 0), vec3(0, 0, -20), ground);  // normal +y
    b.point_light(vec3(0, 10, -20), Spectrum(1.0f));
    return b.build();
}

int edges_at_height(const std::vector<DiffractingEdge>& edges, double y) {
    int n = 0;
    for (const DiffractingEdge& e : edges)
        n += std::abs(e.a.y - y) < 1e-6 && std::abs(e.u.y) < 1e-6 ? 1 : 0;
    return n;
}

}  // namespace

TEST_CASE("resting edges: a box's bottom edges on the ground do not diffract",
          "[render][diffraction]") {
    const auto standing = cube_over_ground(0.0f);
    const auto& edges = standing->data().diffracting_edges;
    CHECK(edges.size() == 8);  // 4 top, 4 vertical
    CHECK(edges_at_height(edges, 0.0) == 0);
    CHECK(edges_at_height(edges, 2.0) == 4);

    const auto lifted = cube_over_ground(0.5f);
    CHECK(lifted->data().diffracting_edges.size() == 12);
    CHECK(edges_at_height(lifted->data().diffracting_edges, 0.5) == 4);

    // A beam at the middle of a wall, 0.3 m above its bottom edge at 3.5 GHz
    // (R_f = 6.4 m holds every edge of the cube): the standing cube's lobe
    // has no piece along the bottom edge, the lifted one's has.
    const DiffractionConfig config = resolve_diffraction([] {
        DiffractionParameters p;
        p.wavelength_m = wavelength_of_frequency(3.5e9);
        return p;
    }());
    const auto bottom_pieces = [&](const Scene& scene, double bottom) {
        diffraction::Lobe lobe;
        DiffractionCounters dc;
        const bool built =
            build_lobe(*scene.data().footprint, config, glm::dvec3(0, bottom + 0.3, -1),
                       glm::dvec3(0, 0, 1), lobe, dc);
        REQUIRE(built);
        const auto& ap = lobe.aperture();
        int n = 0;
        for (const auto& e : ap.edges) {
            const glm::dvec3 mid = ap.p + e.v.x * ap.t + e.v.y * ap.b + e.z * ap.d;
            const glm::dvec3 along = e.e.x * ap.t + e.e.y * ap.b;
            n += std::abs(mid.y - bottom) < 1e-6 && std::abs(along.y) < 1e-9 ? 1 : 0;
        }
        return n;
    };
    CHECK(bottom_pieces(*standing, 0.0) == 0);
    CHECK(bottom_pieces(*lifted, 0.5) > 0);
}

TEST_CASE("resting edges: blocks wall to wall", "[render][diffraction]") {
    // Block A (x in [0, 2]) against a wider block B (x in [2, 4], z from
    // -2 to 2 against A's -1 to 1): A's two vertical edges on the shared wall
    // are concave corners of the scene; B's are free (A does not cover B's
    // face beyond A's own).
    test::SceneBuilder b;
    const int wall = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(0, 0, -1), vec3(2, 3, 1), wall);
    b.box_solid(vec3(2, 0, -2), vec3(4, 3, 2), wall);
    b.point_light(vec3(0, 10, -20), Spectrum(1.0f));
    const auto scene = b.build();
    int at_shared_wall_of_a = 0, at_shared_wall_of_b = 0;
    for (const DiffractingEdge& e : scene->data().diffracting_edges) {
        if (std::abs(e.u.y) < 0.999 || std::abs(e.a.x - 2.0) > 1e-6)
            continue;  // vertical edges on the plane x = 2 only
        if (std::abs(std::abs(e.a.z) - 1.0) < 1e-6)
            ++at_shared_wall_of_a;
        if (std::abs(std::abs(e.a.z) - 2.0) < 1e-6)
            ++at_shared_wall_of_b;
    }
    CHECK(at_shared_wall_of_a == 0);
    CHECK(at_shared_wall_of_b == 2);
}
