#include "geometry/diffracting_edges.h"

#include <cmath>

namespace fsdiff {

namespace {

// The face of triangle `tri` at its edge from `a` along `u`, or false for a
// degenerate triangle.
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

}  // namespace

std::vector<DiffractingEdge> collect_diffracting_edges(const std::vector<Mesh>& meshes,
                                                       const FootprintQuery& query) {
    std::vector<DiffractingEdge> edges;
    for (unsigned mi = 0; mi < meshes.size(); ++mi) {
        if (!query.enabled(mi))
            continue;
        const Mesh& mesh = meshes[mi];
        const EdgeAdjacency& adjacency = query.adjacency(mi);
        for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
            const std::uint8_t candidates = query.candidate_edges(mi, t);
            for (int i = 0; i < 3; ++i) {
                if (!(candidates & (1u << i)))
                    continue;
                const int across = adjacency.neighbour[t][static_cast<std::size_t>(i)];
                if (across >= 0 && static_cast<unsigned>(across) < t)
                    continue;  // listed with the other face
                const glm::uvec3 tri = mesh.triangles[t];
                const glm::dvec3 a(mesh.positions[tri[i]]), b(mesh.positions[tri[(i + 1) % 3]]);
                DiffractingEdge e;
                e.a = a;
                e.length = glm::length(b - a);
                if (!(e.length > 0.0))
                    continue;
                e.u = (b - a) / e.length;
                if (!face_at_edge(mesh, t, a, e.u, e.face[0]))
                    continue;
                e.faces = 1;
                if (across >= 0 &&
                    face_at_edge(mesh, static_cast<std::size_t>(across), a, e.u, e.face[1]))
                    e.faces = 2;
                edges.push_back(e);
            }
        }
    }
    return edges;
}

}  // namespace fsdiff
