// Edge adjacency of a triangle mesh, for the silhouette test of the
// diffraction lobe (docs/ALGORITHM.md section 3, steps 2-3).
//
// Vertices are welded by exact position first: exporters duplicate a vertex
// wherever its normal or texture coordinate changes, so an unwelded glTF
// cube has 24 vertices and no shared edge at all. Exact (bitwise) equality
// is used, not a distance tolerance: positions a tolerance would merge are
// different geometry as far as the BVH is concerned.
//
// Edge i of triangle t runs from vertex i to vertex (i + 1) % 3.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "geometry/mesh.h"

namespace fsdiff {

struct EdgeAdjacency {
    static constexpr int kBoundary = -1;     ///< no triangle across the edge
    static constexpr int kNonManifold = -2;  ///< three or more triangles share it
    /// neighbour[t][i]: the triangle across edge i of triangle t, or a code above.
    std::vector<std::array<int, 3>> neighbour;

    std::size_t welded_vertices = 0;
    std::size_t edges = 0;  ///< distinct edges after welding
    std::size_t boundary_edges = 0;
    std::size_t non_manifold_edges = 0;
    std::size_t feature_edges = 0;  ///< two faces that are not coplanar
    std::size_t inconsistent_edges =
        0;  ///< two faces that traverse it in the same direction (flipped winding)
};

/// A face at one of its edges: its unit front normal n and the unit vector
/// m in its plane, perpendicular to the edge, pointing from the edge into
/// the face (towards its third vertex). World coordinates.
struct EdgeFace {
    glm::dvec3 n{0.0}, m{0.0};
};

/// Triangle `tri` of `mesh` at its edge through `a` with unit direction
/// `u`; false for a degenerate triangle.
bool face_at_edge(const Mesh& mesh, std::size_t tri, const glm::dvec3& a, const glm::dvec3& u,
                  EdgeFace& face);

/// Faces meeting at an edge count as coplanar when their normals differ by
/// less than `feature_angle` (radians).
EdgeAdjacency build_edge_adjacency(const Mesh& mesh, float feature_angle = 1e-3f);

}  // namespace fsdiff
