#include "geometry/footprint_query.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/resting_edges.h"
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
    std::vector<FootprintHit>* maybe;  // enabled triangles near the capsule (unfiltered)
    bool found = false;                // a candidate edge lies in the capsule
};

glm::dvec3 vertex(const Mesh& mesh, unsigned t, int i) {
    return to_double(mesh.positions[mesh.triangles[t][i]]);
}

// Called by Embree for every triangle whose BVH box meets a query ball. Only
// triangles with candidate edges are tested exactly here; the others wait
// until a candidate is known to exist (the skip costs no exact tests).
bool visit(RTCPointQueryFunctionArguments* args) {
    auto* s = static_cast<QueryState*>(args->userPtr);
    const unsigned m = args->geomID, t = args->primID;
    if (!(*s->enabled)[m])
        return false;
    // The capsule's balls overlap: a triangle met by an earlier ball is
    // listed and tested already (looked for among the first few listed
    // only, so that the search stays cheap; the list is made unique below).
    const std::size_t listed = std::min<std::size_t>(s->maybe->size(), 64);
    for (std::size_t i = 0; i < listed; ++i)
        if ((*s->maybe)[i].triangle == t && (*s->maybe)[i].mesh == m)
            return false;
    s->maybe->push_back({m, t});
    if (s->found)
        return false;
    const std::uint8_t c = s->query->candidate_edges(m, t);
    const Mesh& mesh = (*s->meshes)[m];
    for (int i = 0; i < 3 && !s->found; ++i)
        if ((c >> i) & 1u)
            s->found = squared_distance_segments(s->s0, s->s1, vertex(mesh, t, i),
                                                 vertex(mesh, t, (i + 1) % 3)) <= s->r2;
    return false;  // the radius is not changed
}

}  // namespace

FootprintTriangle footprint_triangle(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                     std::size_t t) {
    FootprintTriangle ft;
    for (int i = 0; i < 3; ++i) {
        ft.v[i] = to_double(mesh.positions[mesh.triangles[t][i]]);
        const int n = adjacency.neighbour[t][i];
        if (n >= 0)  // kBoundary and kNonManifold are negative: boundary
            ft.neighbour_normal[i] = to_double(mesh.area_normal(static_cast<std::size_t>(n)));
    }
    return ft;
}

// Edge i of triangle t (neighbour `other`, or a negative code) rests on
// another surface: one of its faces continues flush beyond it.
bool FootprintQuery::edge_rests(const Mesh& mesh, std::size_t t, int i, int other) const {
    const glm::dvec3 a = vertex(mesh, static_cast<unsigned>(t), i);
    const glm::dvec3 b = vertex(mesh, static_cast<unsigned>(t), (i + 1) % 3);
    const glm::dvec3 u = glm::normalize(b - a);
    const auto rests = [&](std::size_t face) {
        EdgeFace f;
        return face_at_edge(mesh, face, a, u, f) && face_rests_beyond_edge(scene_, a, b, f.n, f.m);
    };
    return rests(t) || (other >= 0 && rests(static_cast<std::size_t>(other)));
}

FootprintQuery::FootprintQuery(const EmbreeScene& scene, const std::vector<Mesh>& meshes,
                               const std::vector<bool>& diffracting, float feature_angle)
    : scene_(scene), meshes_(meshes), enabled_(diffracting) {
    enabled_.resize(meshes.size(), false);
    adjacency_.resize(meshes.size());
    candidates_.resize(meshes.size());
    resting_.resize(meshes.size());
    const float cos_feature = std::cos(feature_angle);
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        if (!enabled_[m])
            continue;
        const Mesh& mesh = meshes[m];
        adjacency_[m] = build_edge_adjacency(mesh, feature_angle);
        candidates_[m].assign(mesh.triangles.size(), 0);
        resting_[m].assign(mesh.triangles.size(), 0);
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
                if (candidate && edge_rests(mesh, t, i, other)) {
                    resting_[m][t] |= static_cast<std::uint8_t>(1u << i);
                    candidate = false;
                }
                if (candidate)
                    candidates_[m][t] |= static_cast<std::uint8_t>(1u << i);
            }
        }
    }
}

bool FootprintQuery::gather(const glm::dvec3& p, const glm::dvec3& d, double radius,
                            double half_length, FootprintGather& out,
                            bool keep_without_candidate) const {
    out.triangles.clear();
    out.hits.clear();
    out.has_candidate_edge = false;
    // The capsule is covered by balls along the axis, step <= R_f apart, of
    // radius sqrt(R_f^2 + (step / 2)^2): one enclosing ball would visit the
    // whole of a wall the capsule crosses. The BVH works on float positions:
    // each radius is widened by the rounding of its centre (and a relative
    // margin for Embree's own sphere-box test).
    const int steps =
        radius > 0.0 && half_length > 0.0
            ? static_cast<int>(std::min(std::ceil(2.0 * half_length / radius), 1024.0))
            : 0;
    const double step = steps > 0 ? 2.0 * half_length / steps : 0.0;
    const double ball = std::sqrt(radius * radius + 0.25 * step * step);
    thread_local std::vector<FootprintHit> maybe;
    maybe.clear();
    QueryState state{
        this,  &meshes_, &enabled_, p - half_length * d, p + half_length * d, radius * radius,
        &maybe};
    for (int k = 0; k <= steps; ++k) {
        const glm::dvec3 c = p + (-half_length + k * step) * d;
        RTCPointQuery q;
        q.x = static_cast<float>(c.x);
        q.y = static_cast<float>(c.y);
        q.z = static_cast<float>(c.z);
        const double shift = glm::length(glm::dvec3(q.x, q.y, q.z) - c);
        q.radius = static_cast<float>((ball + shift) * (1.0 + 1e-5)) +
                   4.0f * std::numeric_limits<float>::min();
        q.time = 0.0f;
        RTCPointQueryContext context;
        rtcInitPointQueryContext(&context);
        rtcPointQuery(scene_.handle(), &q, &context, visit, &state);
    }
    out.has_candidate_edge = state.found;
    if (!state.found && !keep_without_candidate)
        return false;
    // Keep the triangles that truly meet the capsule, each once.
    std::sort(maybe.begin(), maybe.end(), [](const FootprintHit& a, const FootprintHit& b) {
        return a.mesh != b.mesh ? a.mesh < b.mesh : a.triangle < b.triangle;
    });
    for (std::size_t i = 0; i < maybe.size(); ++i) {
        if (i > 0 && maybe[i].mesh == maybe[i - 1].mesh &&
            maybe[i].triangle == maybe[i - 1].triangle)
            continue;
        const Mesh& mesh = meshes_[maybe[i].mesh];
        const unsigned t = maybe[i].triangle;
        if (squared_distance_segment_triangle(state.s0, state.s1, vertex(mesh, t, 0),
                                              vertex(mesh, t, 1), vertex(mesh, t, 2)) <= state.r2)
            out.hits.push_back(maybe[i]);
    }
    out.triangles.reserve(out.hits.size());
    for (const FootprintHit& h : out.hits) {
        const Mesh& mesh = meshes_[h.mesh];
        FootprintTriangle ft = footprint_triangle(mesh, adjacency_[h.mesh], h.triangle);
        // A resting edge is passed as if its neighbour were coplanar: never
        // a silhouette (geometry/resting_edges.h).
        for (int i = 0; i < 3; ++i)
            if ((resting_[h.mesh][h.triangle] >> i) & 1u)
                ft.neighbour_normal[i] = to_double(mesh.area_normal(h.triangle));
        out.triangles.push_back(ft);
    }
    return state.found;
}

}  // namespace fsdiff
