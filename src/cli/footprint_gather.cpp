#include "cli/footprint_gather.h"

#include "geometry/edge_adjacency.h"
#include "geometry/footprint_query.h"
#include "geometry/triangle_distance.h"

namespace fsdiff::cli {

namespace {

glm::dvec3 to_double(const vec3& v) {
    return {v.x, v.y, v.z};
}

}  // namespace

Footprint gather_footprint(const std::vector<Mesh>& meshes, const glm::dvec3& p,
                           const glm::dvec3& d, double radius, double half_length) {
    Footprint out;
    const double r2 = radius * radius;
    const glm::dvec3 s0 = p - half_length * d, s1 = p + half_length * d;
    for (const Mesh& mesh : meshes) {
        std::vector<std::size_t> hits;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            if (squared_distance_segment_triangle(s0, s1, to_double(mesh.positions[tri.x]),
                                                  to_double(mesh.positions[tri.y]),
                                                  to_double(mesh.positions[tri.z])) <= r2)
                hits.push_back(t);
        }
        if (hits.empty())
            continue;
        ++out.meshes;
        // Adjacency over the whole mesh: a neighbour outside the footprint still
        // decides whether a shared edge is a silhouette.
        const EdgeAdjacency adjacency = build_edge_adjacency(mesh);
        for (const std::size_t t : hits)
            out.triangles.push_back(footprint_triangle(mesh, adjacency, t));
    }
    return out;
}

}  // namespace fsdiff::cli
