// Closed solids turned outward at load (issue 12). A lobe is built only at
// hits on front faces, and its silhouette test and exit points take the
// front side as the obstacle's outside (docs/ALGORITHM.md sections 3 and 6),
// so a closed mesh wound inward (Sionna RT's scenes' boxes, a mirrored
// export) diffracts from the wrong side, silently. Each closed part of a
// mesh (triangles joined across edges shared by exactly two of them, every
// edge so shared) is wound consistently and turned so that its signed
// volume is positive: its front faces then face out. Open and non-manifold
// parts are left as they are (a thin screen has no inside).
//
// Vertices are welded by exact position, as for the edge adjacency
// (geometry/edge_adjacency.h). Units: m.
#pragma once

#include <cstddef>

#include "geometry/mesh.h"

namespace fsdiff {

struct OrientationFix {
    std::size_t closed_parts = 0;      ///< closed, orientable parts found
    std::size_t turned_parts = 0;      ///< ... of which some triangles were turned
    std::size_t turned_triangles = 0;  ///< triangles whose winding was reversed
};

/// Winds every closed part of `mesh` consistently and outward (see above),
/// reversing triangles in place (two of their indices swapped).
OrientationFix orient_closed_parts(Mesh& mesh);

}  // namespace fsdiff
