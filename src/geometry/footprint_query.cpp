#include "geometry/footprint_query.h"

#include <cmath>

#include "geometry/triangle_distance.h"

namespace fsdiff {

namespace {

glm::dvec3 to_double(const vec3& v) {
    return {v.x, v.y, v.z};
}

struct QueryState {
    const FootprintQuery* query;
    const std::vector<Mesh>* meshes;
    const std::vector<bool>* enabled;
    glm::dvec3 s0, s1;  // the axis segment
    double r2;
    FootprintGather* out;
};

}  // namespace

FootprintQuery::FootprintQuery(const EmbreeScene& scene, const std::vector<Mesh>& meshes,
                               const std::vector<bool>& diffracting, float feature_angle)
    : scene_(scene), meshes_(meshes), enabled_(diffracting) {
    enabled_.resize(meshes.size(), false);
    adjacency_.resize(meshes.size());
    candidates_.resize(meshes.size());
    const float cos_feature = std::cos(feature_angle);
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        if (!enabled_[m])
            continue;
        const Mesh& mesh = meshes[m];
        adjacency_[m] = build_edge_adjacency(mesh, feature_angle);
        candidates_[m].assign(mesh.triangles.size(), 0);
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const vec3 n = mesh.area_normal(t);
            for (int i = 0; i < 3; ++i) {
                const int other = adjacency_[m].neighbour[t][i];
                bool candidate = other < 0;  // boundary or non-manifold
                if (!candidate) {
                    const vec3 no = mesh.area_normal(static_cast<std::size_t>(other));
                    const float len = glm::length(n) * glm::length(no);
                    candidate = !(len > 0.0f) || glm::dot(n, no) < cos_feature * len;
                }
                if (candidate)
                    candidates_[m][t] |= static_cast<std::uint8_t>(1u << i);
            }
        }
    }
}

bool FootprintQuery::gather(const glm::dvec3& p, const glm::dvec3& d, double radius,
                            double half_length, FootprintGather& out) const {
    out.triangles.clear();
    out.hits.clear();
    out.has_candidate_edge = false;
    // The BVH works on float positions: widen the radius by the rounding of
    // p (and a relative margin for Embree's own sphere-box test).
    RTCPointQuery q;
    q.x = static_cast<float>(p.x);
    q.y = static_cast<float>(p.y);
    q.z = static_cast<float>(p.z);
    const double shift = glm::length(glm::dvec3(q.x, q.y, q.z) - p);
    const double ball = radius + half_length;  // encloses the capsule
    q.radius = static_cast<float>((ball + shift) * (1.0 + 1e-5)) +
               4.0f * std::numeric_limits<float>::min();
    q.time = 0.0f;
    QueryState state{
        this, &meshes_, &enabled_, p - half_length * d, p + half_length * d, radius * radius, &out};
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(
        scene_.handle(), &q, &context,
        [](RTCPointQueryFunctionArguments* args) -> bool {
            auto* s = static_cast<QueryState*>(args->userPtr);
            const unsigned m = args->geomID, t = args->primID;
            if (!(*s->enabled)[m])
                return false;
            const Mesh& mesh = (*s->meshes)[m];
            const glm::uvec3 idx = mesh.triangles[t];
            const glm::dvec3 v[3] = {to_double(mesh.positions[idx.x]),
                                     to_double(mesh.positions[idx.y]),
                                     to_double(mesh.positions[idx.z])};
            if (!(squared_distance_segment_triangle(s->s0, s->s1, v[0], v[1], v[2]) <= s->r2))
                return false;
            s->out->hits.push_back({m, t});
            if (!s->out->has_candidate_edge) {
                const std::uint8_t c = s->query->candidate_edges(m, t);
                for (int i = 0; i < 3; ++i)
                    if ((c >> i) & 1u)
                        s->out->has_candidate_edge =
                            s->out->has_candidate_edge ||
                            squared_distance_segments(s->s0, s->s1, v[i], v[(i + 1) % 3]) <= s->r2;
            }
            return false;  // the radius is not changed
        },
        &state);
    if (!out.has_candidate_edge) {
        out.hits.clear();
        return false;
    }
    out.triangles.reserve(out.hits.size());
    for (const FootprintHit& h : out.hits) {
        const Mesh& mesh = meshes_[h.mesh];
        diffraction::FootprintTriangle ft;
        for (int i = 0; i < 3; ++i) {
            ft.v[i] = to_double(mesh.positions[mesh.triangles[h.triangle][i]]);
            const int n = adjacency_[h.mesh].neighbour[h.triangle][i];
            if (n >= 0)  // boundary and non-manifold edges are passed as boundaries
                ft.neighbour_normal[i] = to_double(mesh.area_normal(static_cast<std::size_t>(n)));
        }
        out.triangles.push_back(ft);
    }
    return true;
}

}  // namespace fsdiff
