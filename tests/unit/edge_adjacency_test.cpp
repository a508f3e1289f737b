#include <catch2/catch.hpp>

#include "geometry/edge_adjacency.h"

using namespace fsdiff;

namespace {
// An unwelded unit cube as exporters write it: 4 vertices per face (24 in
// all), two triangles per face, outward counter-clockwise winding.
Mesh unwelded_cube() {
    Mesh m;
    const vec3 corner[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    for (const auto& f : faces) {
        const auto base = static_cast<unsigned>(m.positions.size());
        for (int i = 0; i < 4; ++i)
            m.positions.push_back(corner[f[i]]);
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
    }
    return m;
}
}  // namespace

TEST_CASE("edge adjacency: an unwelded cube is welded into a closed manifold", "[geometry]") {
    const Mesh cube = unwelded_cube();
    REQUIRE(cube.positions.size() == 24);
    const EdgeAdjacency adj = build_edge_adjacency(cube);
    CHECK(adj.welded_vertices == 8);
    CHECK(adj.edges == 18);  // 12 cube edges + 6 face diagonals
    CHECK(adj.boundary_edges == 0);
    CHECK(adj.non_manifold_edges == 0);
    CHECK(adj.feature_edges == 12);  // the diagonals are coplanar
    CHECK(adj.inconsistent_edges == 0);
    for (const auto& n : adj.neighbour)
        for (int t : n)
            CHECK(t >= 0);
}

TEST_CASE("edge adjacency: open, non-manifold and flipped meshes", "[geometry]") {
    Mesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    EdgeAdjacency a = build_edge_adjacency(quad);
    CHECK(a.edges == 5);
    CHECK(a.boundary_edges == 4);
    CHECK(a.feature_edges == 0);
    CHECK(a.neighbour[0][2] == 1);  // edge 2 of triangle 0 is 2 -> 0, the diagonal
    CHECK(a.neighbour[0][0] == EdgeAdjacency::kBoundary);

    Mesh fin = quad;  // a third triangle on the diagonal: non-manifold
    fin.positions.push_back({0.5f, 0.5f, 1.0f});
    fin.triangles.push_back({0, 2, 4});
    a = build_edge_adjacency(fin);
    CHECK(a.non_manifold_edges == 1);
    CHECK(a.neighbour[0][2] == EdgeAdjacency::kNonManifold);
    CHECK(a.neighbour[2][0] == EdgeAdjacency::kNonManifold);

    Mesh flipped = quad;
    std::swap(flipped.triangles[1].y, flipped.triangles[1].z);
    a = build_edge_adjacency(flipped);
    CHECK(a.inconsistent_edges == 1);
    CHECK(a.feature_edges == 0);  // still coplanar

    Mesh signed_zero;  // -0 and +0 weld together
    signed_zero.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-0.0f, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    signed_zero.triangles = {{0, 1, 2}, {3, 4, 5}};
    CHECK(build_edge_adjacency(signed_zero).welded_vertices == 4);
}
