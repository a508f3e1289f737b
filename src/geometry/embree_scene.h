// The Embree BVH over all meshes of a scene and the ray queries on it.
// geomID of a hit equals the index of its mesh in the mesh list given to
// build(); primID the triangle index within that mesh.
//
// Embree is the geometry layer's own dependency: this header names its
// handles only as opaque pointers, so no layer above includes Embree.
#pragma once

#include <limits>
#include <vector>

#include "core/math.h"
#include "geometry/mesh.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace fsdiff {

/// RayHit::mesh of a ray that hit nothing (Embree's RTC_INVALID_GEOMETRY_ID).
constexpr unsigned kNoMesh = ~0u;

struct RayHit {
    float t = std::numeric_limits<float>::infinity();  ///< in units of |dir|
    unsigned mesh = kNoMesh;
    unsigned triangle = 0;
    float b1 = 0, b2 = 0;  ///< barycentrics of vertices 1 and 2
    bool valid() const { return mesh != kNoMesh; }
};

class EmbreeScene {
  public:
    EmbreeScene();
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Builds the BVH; the meshes must outlive this object unchanged.
    void build(const std::vector<Mesh>& meshes);

    /// Closest hit along o + t d for t in [0, tfar).
    RayHit intersect(const vec3& o, const vec3& d,
                     float tfar = std::numeric_limits<float>::infinity()) const;
    /// True if anything is hit for t in [0, tfar).
    bool occluded(const vec3& o, const vec3& d,
                  float tfar = std::numeric_limits<float>::infinity()) const;

    /// Embree's RTCScene, for the geometry layer's own queries.
    RTCSceneTy* handle() const { return scene_; }

  private:
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
};

}  // namespace fsdiff
