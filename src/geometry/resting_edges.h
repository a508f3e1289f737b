// Edges that rest on another surface do not diffract (docs/DIFFRACTION.md,
// "Resting edges"): where a building's bottom face lies on the ground, or
// two blocks stand wall to wall, the edge between the face that rests and
// its neighbour is a concave corner of the scene, not a free edge, though
// its own mesh alone would make it a convex silhouette. Its footprint
// would otherwise emit an edge wave there and start diffracted rays below
// the ground.
//
// The test, for a face with unit front normal n and unit in-face direction
// m (perpendicular to the edge, pointing into the face): the face rests on
// a surface beyond the edge if, at 1/4, 1/2 and 3/4 of the edge, a short
// ray across the face's plane, just beyond the edge (from q + eps n along
// -n, q = edge point - eps m, length 2 eps), hits something.
// eps = max(1e-3 |edge|, 1e-5 (largest coordinate + 1)), m.
#pragma once

#include "geometry/embree_scene.h"

namespace fsdiff {

bool face_rests_beyond_edge(const EmbreeScene& bvh, const glm::dvec3& a, const glm::dvec3& b,
                            const glm::dvec3& n, const glm::dvec3& m);

}  // namespace fsdiff
