// The scene's diffracting edges as segments, for the edge connections of
// render/edge_connection.h (docs/ALGORITHM.md section 6b): every edge of a
// diffraction-enabled mesh that can be a silhouette for some beam
// (geometry/footprint_query.h: a boundary, non-manifold or feature edge),
// once, with the one or two faces that meet there.
//
// Frames: `u` is the unit direction of the edge (a -> a + length u); each
// face is an EdgeFace (geometry/edge_adjacency.h: unit normal n, in-face
// direction m from the edge into the face).
// A two-face edge is convex where m[0] . n[1] < 0. A boundary or
// non-manifold edge has one face per triangle that meets it (each
// diffracts on its own, as in the footprint's aperture).
// Units: metres, world coordinates.
#pragma once

#include <vector>

#include "geometry/footprint_query.h"
#include "geometry/mesh.h"

namespace fsdiff {

struct DiffractingEdge {
    glm::dvec3 a{0.0}, u{1, 0, 0};
    double length = 0;
    EdgeFace face[2];
    int faces = 1;
};

/// The candidate edges of the meshes `query` enables, in (mesh, triangle,
/// edge) order. Degenerate triangles and zero-length edges are skipped.
std::vector<DiffractingEdge> collect_diffracting_edges(const std::vector<Mesh>& meshes,
                                                       const FootprintQuery& query);

}  // namespace fsdiff
