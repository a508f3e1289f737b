#include "geometry/diffracting_edges.h"

#include <cmath>

namespace fsdiff {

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
