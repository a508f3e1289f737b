// The footprint query of the diffraction lobe (docs/ALGORITHM.md section 3,
// step 1): every triangle of diffraction-enabled geometry, from every
// mesh, that meets the footprint, found through Embree's BVH
// (rtcPointQuery with balls along the beam axis) and tested exactly in
// double precision.
//
// The footprint is the capsule of radius R_f around the beam's axis
// segment p + s d, |s| <= h (h = kFootprintDepthRadii R_f), not the ball
// B(p, R_f) of the specification (docs/ALGORITHM.md section 3): the aperture is the obstacle's
// *projection*, clipped to the disc |q| <= R_f, and on a face inclined by theta the ball reaches
// only R_f cos(theta) in projection (R_f / 2 at 60 degrees). The gathered part would then end
// inside the beam at an edge that nothing emits (its neighbour is a front face outside the ball): a
// 60-degree half plane lost 13 % of P_A (0.362 instead of 0.416) and changed its lobe by 48 %
// (docs/DIFFRACTION.md). h = 3 R_f covers the whole disc for faces inclined up to 71.6 degrees.
//
// The common case is cheap. At construction every triangle edge is
// classified once: it can be a silhouette for some beam direction only if
// it is a mesh boundary, non-manifold, or a feature edge (its two faces are
// not coplanar, geometry/edge_adjacency.h). An edge between coplanar faces
// is never a silhouette (both faces are front or both back). A footprint
// that meets no candidate edge (a flat wall, the inside of a face) has no lobe:
// gather() says so after the one BVH query, without building anything.
//
// Units: metres, world coordinates. Embree's BVH is in single precision;
// the query radius is widened by the rounding of p to float, so no
// triangle within the radius (computed in double) is missed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/footprint_triangle.h"
#include "geometry/edge_adjacency.h"
#include "geometry/embree_scene.h"

namespace fsdiff {

/// Half-length of the footprint capsule along the beam, in units of R_f.
constexpr double kFootprintDepthRadii = 3.0;

struct FootprintHit {
    unsigned mesh = 0, triangle = 0;
};

struct FootprintGather {
    std::vector<FootprintTriangle> triangles;  ///< for build_aperture
    std::vector<FootprintHit> hits;            ///< the same triangles, by id
    bool has_candidate_edge = false;           ///< a silhouette candidate edge meets the footprint
};

/// Triangle t of `mesh` as the aperture builder takes it: world positions
/// in double and, per edge, the neighbour's normal from `adjacency`;
/// boundary and non-manifold edges get none (each face there diffracts on
/// its own, docs/DIFFRACTION.md).
FootprintTriangle footprint_triangle(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                     std::size_t t);

class FootprintQuery {
  public:
    /// `diffracting[m]` enables mesh m; the scene and meshes must outlive
    /// this object unchanged. Adjacency is built here (once per mesh).
    FootprintQuery(const EmbreeScene& scene, const std::vector<Mesh>& meshes,
                   const std::vector<bool>& diffracting, float feature_angle = 1e-3f);

    /// Fills `out` with the enabled triangles within `radius` (m) of the
    /// axis segment p + s d, |s| <= half_length (m; d a unit vector), in
    /// the order (mesh, triangle); returns false, with `out` empty, when no
    /// silhouette candidate edge of them is that close (then the renderer
    /// has no lobe). `keep_without_candidate` keeps the triangles even then
    /// (the return value is the same): `fsdiff pattern` builds the lobe of
    /// whatever the capsule holds, since the aperture takes silhouette
    /// edges out to R_f + sigma. Thread-safe.
    bool gather(const glm::dvec3& p, const glm::dvec3& d, double radius, double half_length,
                FootprintGather& out, bool keep_without_candidate = false) const;

    /// Mesh `mesh` diffracts; adjacency() and candidate_edges() are only
    /// valid for such meshes.
    bool enabled(unsigned mesh) const { return mesh < enabled_.size() && enabled_[mesh]; }
    const EdgeAdjacency& adjacency(unsigned mesh) const { return adjacency_[mesh]; }
    /// Bit i set: edge i of the triangle can be a silhouette.
    std::uint8_t candidate_edges(unsigned mesh, unsigned triangle) const {
        return candidates_[mesh][triangle];
    }

    /// Bit i set: edge i of the triangle rests on another surface and never
    /// diffracts (geometry/resting_edges.h); it is then not a candidate.
    std::uint8_t resting_edges(unsigned mesh, unsigned triangle) const {
        return resting_[mesh][triangle];
    }

  private:
    bool edge_rests(const Mesh& mesh, std::size_t t, int i, int other) const;

    const EmbreeScene& scene_;
    const std::vector<Mesh>& meshes_;
    std::vector<bool> enabled_;
    std::vector<EdgeAdjacency> adjacency_;
    std::vector<std::vector<std::uint8_t>> candidates_;
    std::vector<std::vector<std::uint8_t>> resting_;
};

}  // namespace fsdiff
