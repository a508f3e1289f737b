#include "geometry/resting_edges.h"

#include <algorithm>
#include <cmath>

namespace fsdiff {

bool face_rests_beyond_edge(const EmbreeScene& bvh, const glm::dvec3& a, const glm::dvec3& b,
                            const glm::dvec3& n, const glm::dvec3& m) {
    const glm::dvec3 big = glm::max(glm::abs(a), glm::abs(b));
    const double scale = std::max({big.x, big.y, big.z}) + 1.0;
    const double eps = std::max(1e-3 * glm::length(b - a), 1e-5 * scale);
    for (const double f : {0.25, 0.5, 0.75}) {
        const glm::dvec3 q = a + f * (b - a) - eps * m;
        const vec3 o(q + eps * n);
        if (!bvh.occluded(o, vec3(-2.0 * eps * n), 1.0f))
            return false;
    }
    return true;
}

}  // namespace fsdiff
