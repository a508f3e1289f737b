// Robust ray origins: a ray spawned from a surface point must never hit the
// surface it leaves, at any scale of coordinates.
//
// The hit point is reconstructed from the triangle's vertices and the
// barycentrics (not from o + t d, whose error grows with t), and carries a
// conservative bound on its floating-point error: each product and sum of the
// barycentric combination contributes at most a few ulps of the magnitudes
// involved. The bound is made isotropic (the largest axis bound on every
// axis) because the ray-triangle test that later decides whether the surface
// is hit again mixes all coordinates: a floor at exactly y = 0 has no error
// in y, yet Embree's test for it carries the rounding of x and z. The
// spawned origin is moved along the geometric normal past that error ball, to
// the side the new ray travels, then rounded one more ulp away.
#pragma once

#include <cmath>
#include <limits>

#include "core/math.h"

namespace fsdiff {

/// gamma(n) = n eps / (1 - n eps): bound on the relative error of n
/// floating-point operations (Higham).
constexpr float gamma_bound(int n) {
    constexpr float eps = std::numeric_limits<float>::epsilon() * 0.5f;
    return (static_cast<float>(n) * eps) / (1.0f - static_cast<float>(n) * eps);
}

struct SurfacePoint {
    vec3 p;      ///< world position (m)
    vec3 error;  ///< absolute error bound of each coordinate of p (m)
};

/// p = b0 v0 + b1 v1 + b2 v2 with b0 = 1 - b1 - b2, and its error bound.
inline SurfacePoint surface_point(const vec3& v0, const vec3& v1, const vec3& v2, float b1,
                                  float b2) {
    const float b0 = 1.0f - b1 - b2;
    SurfacePoint sp;
    sp.p = b0 * v0 + b1 * v1 + b2 * v2;
    const vec3 axis_error =
        gamma_bound(7) * (glm::abs(b0 * v0) + glm::abs(b1 * v1) + glm::abs(b2 * v2));
    sp.error = vec3(std::max(axis_error.x, std::max(axis_error.y, axis_error.z)));
    return sp;
}

/// The origin for a ray leaving `sp` in direction w; n is the geometric
/// normal (unit, either orientation).
inline vec3 offset_ray_origin(const SurfacePoint& sp, const vec3& n, const vec3& w) {
    const float d = glm::dot(glm::abs(n), sp.error);
    vec3 offset = d * n;
    if (glm::dot(w, n) < 0.0f)
        offset = -offset;
    vec3 po = sp.p + offset;
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0.0f)
            po[i] = std::nextafter(po[i], std::numeric_limits<float>::infinity());
        else if (offset[i] < 0.0f)
            po[i] = std::nextafter(po[i], -std::numeric_limits<float>::infinity());
    }
    return po;
}

}  // namespace fsdiff
