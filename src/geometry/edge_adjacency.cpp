#include "geometry/edge_adjacency.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

namespace fsdiff {

namespace {

struct PositionKey {
    std::uint32_t bits[3];
    bool operator==(const PositionKey& o) const {
        return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
};
struct PositionHash {
    std::size_t operator()(const PositionKey& k) const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint32_t b : k.bits)
            h = (h ^ b) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};
PositionKey key_of(vec3 p) {
    // +0 and -0 are the same point.
    for (int i = 0; i < 3; ++i)
        if (p[i] == 0.0f)
            p[i] = 0.0f;
    PositionKey k;
    std::memcpy(k.bits, &p[0], sizeof k.bits);
    return k;
}

struct EdgeUse {
    int triangle, edge;
    bool forward;  // traversed from the lower welded id to the higher one
};

}  // namespace

EdgeAdjacency build_edge_adjacency(const Mesh& mesh, float feature_angle) {
    EdgeAdjacency adj;
    const std::size_t n = mesh.triangles.size();
    adj.neighbour.assign(
        n, {EdgeAdjacency::kBoundary, EdgeAdjacency::kBoundary, EdgeAdjacency::kBoundary});

    std::unordered_map<PositionKey, std::uint32_t, PositionHash> ids;
    std::vector<std::uint32_t> welded(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        welded[v] = ids.emplace(key_of(mesh.positions[v]), static_cast<std::uint32_t>(ids.size()))
                        .first->second;
    adj.welded_vertices = ids.size();

    std::unordered_map<std::uint64_t, std::vector<EdgeUse>> uses;
    for (std::size_t t = 0; t < n; ++t)
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t a = welded[mesh.triangles[t][i]],
                                b = welded[mesh.triangles[t][(i + 1) % 3]];
            if (a == b)
                continue;  // a collapsed edge borders nothing
            const std::uint64_t key =
                (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
            uses[key].push_back({static_cast<int>(t), i, a < b});
        }
    adj.edges = uses.size();
    const float cos_feature = std::cos(feature_angle);
    for (const auto& [key, list] : uses) {
        if (list.size() == 1) {
            ++adj.boundary_edges;
            continue;
        }
        if (list.size() > 2) {
            ++adj.non_manifold_edges;
            for (const EdgeUse& u : list)
                adj.neighbour[u.triangle][u.edge] = EdgeAdjacency::kNonManifold;
            continue;
        }
        const EdgeUse& u = list[0];
        const EdgeUse& w = list[1];
        adj.neighbour[u.triangle][u.edge] = w.triangle;
        adj.neighbour[w.triangle][w.edge] = u.triangle;
        if (u.forward == w.forward)
            ++adj.inconsistent_edges;
        const vec3 nu = glm::normalize(mesh.area_normal(static_cast<std::size_t>(u.triangle)));
        const vec3 nw = glm::normalize(mesh.area_normal(static_cast<std::size_t>(w.triangle)));
        // With flipped winding one normal points the other way; coplanar either way.
        if (std::abs(glm::dot(nu, nw)) < cos_feature)
            ++adj.feature_edges;
    }
    return adj;
}

bool face_at_edge(const Mesh& mesh, std::size_t tri, const glm::dvec3& a, const glm::dvec3& u,
                  EdgeFace& face) {
    const glm::dvec3 normal(mesh.area_normal(tri));
    const double len = glm::length(normal);
    if (!(len > 0.0) || !std::isfinite(len))
        return false;
    face.n = normal / len;
    // In the face's plane, perpendicular to the edge: towards the face's
    // third vertex, which is the centroid's side.
    const glm::uvec3 t = mesh.triangles[tri];
    const glm::dvec3 centroid = (glm::dvec3(mesh.positions[t.x]) + glm::dvec3(mesh.positions[t.y]) +
                                 glm::dvec3(mesh.positions[t.z])) /
                                3.0;
    glm::dvec3 m = glm::cross(face.n, u);
    if (glm::dot(m, centroid - a) < 0.0)
        m = -m;
    face.m = m;
    return true;
}

}  // namespace fsdiff
