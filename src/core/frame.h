// Orthonormal frames. Local shading frames have the normal along +z;
// `to_local` / `to_world` convert directions between world and that frame.
#pragma once

#include "core/math.h"

namespace fsdiff {

struct Frame {
    vec3 s, t, n;  // right-handed: s x t = n

    Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
    /// Frame around the unit vector n (Duff et al. 2017, "Building an
    /// orthonormal basis, revisited"). The tangents jump across the whole
    /// equator n.z = 0 (s.z changes sign there): fine for isotropic models,
    /// not for anything that depends on the tangent direction.
    explicit Frame(const vec3& normal) : n(normal) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        s = vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        t = vec3(b, sign + n.y * n.y * a, -n.y);
    }
    vec3 to_local(const vec3& w) const {
        return vec3(glm::dot(w, s), glm::dot(w, t), glm::dot(w, n));
    }
    vec3 to_world(const vec3& w) const { return s * w.x + t * w.y + n * w.z; }
};

}  // namespace fsdiff
