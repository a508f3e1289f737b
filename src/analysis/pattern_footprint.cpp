#include "analysis/pattern_footprint.h"

#include <algorithm>

#include "geometry/footprint_query.h"
#include "geometry/triangle_distance.h"

namespace fsdiff::analysis {

namespace {

glm::dvec3 to_double(const vec3& v) {
    return {v.x, v.y, v.z};
}

// The triangles within the capsule by exact distance to each one. Only for
// a capsule that holds no silhouette candidate edge within R_f, where
// FootprintQuery::gather keeps nothing: its triangles can still carry a
// lobe, since the aperture takes silhouette edges out to R_f + sigma
// (aperture.cpp, kEdgeMarginSigmas), and `fsdiff pattern` has always built
// the lobe of everything the capsule holds.
std::vector<FootprintHit> hits_by_scan(const std::vector<Mesh>& meshes, const glm::dvec3& p,
                                       const glm::dvec3& d, double radius, double half_length) {
    std::vector<FootprintHit> hits;
    const glm::dvec3 s0 = p - half_length * d, s1 = p + half_length * d;
    const double r2 = radius * radius;
    for (unsigned m = 0; m < meshes.size(); ++m) {
        const Mesh& mesh = meshes[m];
        for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            if (squared_distance_segment_triangle(s0, s1, to_double(mesh.positions[tri.x]),
                                                  to_double(mesh.positions[tri.y]),
                                                  to_double(mesh.positions[tri.z])) <= r2)
                hits.push_back({m, t});
        }
    }
    return hits;
}

}  // namespace

std::vector<diffraction::FootprintTriangle> gather_pattern_footprint(const detail::SceneData& scene,
                                                                     const glm::dvec3& p,
                                                                     const glm::dvec3& d,
                                                                     double radius,
                                                                     double half_length) {
    const FootprintQuery query(scene.bvh, scene.meshes,
                               std::vector<bool>(scene.meshes.size(), true));
    FootprintGather gather;
    std::vector<FootprintHit> hits = query.gather(p, d, radius, half_length, gather)
                                         ? std::move(gather.hits)
                                         : hits_by_scan(scene.meshes, p, d, radius, half_length);
    std::sort(hits.begin(), hits.end(), [](const FootprintHit& a, const FootprintHit& b) {
        return a.mesh != b.mesh ? a.mesh < b.mesh : a.triangle < b.triangle;
    });
    // Adjacency over the whole mesh: a neighbour outside the footprint still
    // decides whether a shared edge is a silhouette.
    std::vector<diffraction::FootprintTriangle> triangles;
    triangles.reserve(hits.size());
    for (const FootprintHit& h : hits)
        triangles.push_back(
            footprint_triangle(scene.meshes[h.mesh], query.adjacency(h.mesh), h.triangle));
    return triangles;
}

}  // namespace fsdiff::analysis
