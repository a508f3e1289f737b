// The obstacle one diffraction lobe sees: every triangle of a loaded scene
// that meets the ball B(p, R_f) around the beam point, with the normals of
// its neighbours for the silhouette test (diffraction/aperture.h).
//
// Brute force over all meshes (what `fsdiff pattern` needs for one beam);
// the renderer will gather through its BVH instead. The ball, not the
// footprint's cylinder: geometry far up- or downstream of p along the beam
// is a different interaction of the path, not part of this one.
#pragma once

#include <cstddef>
#include <vector>

#include "diffraction/aperture.h"
#include "geometry/mesh.h"

namespace fsdiff::cli {

struct Footprint {
    std::vector<diffraction::FootprintTriangle> triangles;
    std::size_t meshes = 0;  ///< meshes with at least one triangle in the ball
};

/// The triangles of `meshes` (world coordinates, m) within `radius` (m) of
/// p. Neighbour normals come from each mesh's welded edge adjacency
/// (geometry/edge_adjacency.h): an edge with no neighbour, or shared by
/// three or more faces (non-manifold), is passed as a boundary edge, so
/// each face there diffracts on its own (docs/DIFFRACTION.md). Meshes are
/// not welded to each other: each is its own surface.
Footprint gather_footprint(const std::vector<Mesh>& meshes, const glm::dvec3& p, double radius);

}  // namespace fsdiff::cli
