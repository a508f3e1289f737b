// The obstacle of one `fsdiff pattern` beam: every triangle of a loaded
// scene, from every mesh (diffracting or not), that meets the footprint
// capsule around the beam's axis (radius R_f, half-length h along d;
// geometry/footprint_query.h says why a capsule), with the normals of its
// welded neighbours for the silhouette test (diffraction/aperture.h).
#pragma once

#include <vector>

#include "diffraction/aperture.h"
#include "render/scene_data.h"

namespace fsdiff::analysis {

/// The triangles of `scene`'s meshes (world coordinates, m) within
/// `radius` (m) of the segment p + s d, |s| <= half_length (m; d a unit
/// vector), mesh by mesh, triangle indices ascending: the order fixes the
/// order of the lobe's edge pieces and so its last bits. Found through the
/// scene's BVH (FootprintQuery with every mesh enabled, built here: one
/// beam pays for the adjacency of every mesh once).
std::vector<diffraction::FootprintTriangle> gather_pattern_footprint(const detail::SceneData& scene,
                                                                     const glm::dvec3& p,
                                                                     const glm::dvec3& d,
                                                                     double radius,
                                                                     double half_length);

}  // namespace fsdiff::analysis
