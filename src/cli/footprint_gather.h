// The obstacle one diffraction lobe sees: every triangle of a loaded scene
// that meets the footprint capsule around the beam's axis (radius R_f,
// half-length h along d; geometry/footprint_query.h says why a capsule and
// not the ball of ALGORITHM.md), with the normals of its neighbours for the
// silhouette test (diffraction/aperture.h).
//
// Brute force over all meshes (what `fsdiff pattern` needs for one beam);
// the renderer gathers through its BVH (geometry/footprint_query.h).

#pragma once

#include <cstddef>
#include <vector>

#include "diffraction/aperture.h"
#include "geometry/mesh.h"

namespace fsdiff::cli {

struct Footprint {
    std::vector<diffraction::FootprintTriangle> triangles;
    std::size_t meshes = 0;  ///< meshes with at least one triangle in the footprint
};

/// The triangles of `meshes` (world coordinates, m) within `radius` (m) of
/// the segment p + s d, |s| <= half_length (m; d a unit vector; 0 gives the
/// ball around p). Neighbour normals come from each mesh's welded edge adjacency
/// (geometry/edge_adjacency.h): an edge with no neighbour, or shared by
/// three or more faces (non-manifold), is passed as a boundary edge, so
/// each face there diffracts on its own (docs/DIFFRACTION.md). Meshes are
/// not welded to each other: each is its own surface.
Footprint gather_footprint(const std::vector<Mesh>& meshes, const glm::dvec3& p,
                           const glm::dvec3& d, double radius, double half_length);

}  // namespace fsdiff::cli
