// The Embree BVH over all meshes of a scene and the ray queries on it.
// geomID of a hit equals the index of its mesh in the mesh list given to
// build(); primID the triangle index within that mesh.
#pragma once

#include <embree3/rtcore.h>

#include <limits>
#include <vector>

#include "core/math.h"
#include "geometry/mesh.h"

namespace fsdiff {

struct RayHit {
    float t = std::numeric_limits<float>::infinity();  ///< in units of |dir|
    unsigned mesh = RTC_INVALID_GEOMETRY_ID;
    unsigned triangle = 0;
    float b1 = 0, b2 = 0;  ///< barycentrics of vertices 1 and 2
    bool valid() const { return mesh != RTC_INVALID_GEOMETRY_ID; }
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

    RTCScene handle() const { return scene_; }

  private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

}  // namespace fsdiff
