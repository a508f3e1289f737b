#include "analysis/pattern_footprint.h"

#include "geometry/footprint_query.h"

namespace fsdiff::analysis {

std::vector<diffraction::FootprintTriangle> gather_pattern_footprint(const detail::SceneData& scene,
                                                                     const glm::dvec3& p,
                                                                     const glm::dvec3& d,
                                                                     double radius,
                                                                     double half_length) {
    const FootprintQuery query(scene.bvh, scene.meshes,
                               std::vector<bool>(scene.meshes.size(), true));
    FootprintGather gather;
    query.gather(p, d, radius, half_length, gather, /*keep_without_candidate=*/true);
    return std::move(gather.triangles);
}

}  // namespace fsdiff::analysis
