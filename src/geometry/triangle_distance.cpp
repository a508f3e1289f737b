#include "geometry/triangle_distance.h"

#include <algorithm>

namespace fsdiff {

namespace {

// Closest point of the triangle to p by Voronoi regions (Ericson 5.1.5).
glm::dvec3 closest_point(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                         const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return a + (d1 / (d1 - d3)) * ab;
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double sum = va + vb + vc;
    if (!(sum > 0.0)) {
        // Collinear vertices slipped through every edge region (rounding):
        // the nearest of the three edges' closest points.
        glm::dvec3 best = a;
        double best_d2 = glm::dot(ap, ap);
        const glm::dvec3 v[3] = {a, b, c};
        for (int i = 0; i < 3; ++i) {
            const glm::dvec3 s = v[i], e = v[(i + 1) % 3] - v[i];
            const double len2 = glm::dot(e, e);
            const double t = len2 > 0.0 ? std::clamp(glm::dot(p - s, e) / len2, 0.0, 1.0) : 0.0;
            const glm::dvec3 q = s + t * e;
            if (glm::dot(p - q, p - q) < best_d2) {
                best = q;
                best_d2 = glm::dot(p - q, p - q);
            }
        }
        return best;
    }
    return a + (vb / sum) * ab + (vc / sum) * ac;
}

}  // namespace

double squared_distance_to_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                    const glm::dvec3& c) {
    const glm::dvec3 q = closest_point(p, a, b, c);
    return glm::dot(p - q, p - q);
}

double squared_distance_to_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 e = b - a;
    const double len2 = glm::dot(e, e);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, e) / len2, 0.0, 1.0) : 0.0;
    const glm::dvec3 q = a + t * e;
    return glm::dot(p - q, p - q);
}

}  // namespace fsdiff
