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

double squared_distance_segments(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                                 const glm::dvec3& q1) {
    const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
    double s = 0.0, t = 0.0;
    if (a <= 0.0 && e <= 0.0) {
        // both points
    } else if (a <= 0.0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = glm::dot(d1, r);
        if (e <= 0.0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = glm::dot(d1, d2), denom = a * e - b * b;
            s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    const glm::dvec3 x = p0 + s * d1 - (q0 + t * d2);
    return glm::dot(x, x);
}

double squared_distance_segment_triangle(const glm::dvec3& s0, const glm::dvec3& s1,
                                         const glm::dvec3& a, const glm::dvec3& b,
                                         const glm::dvec3& c) {
    // Does the segment pierce the triangle? Then the distance is 0.
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double h0 = glm::dot(n, s0 - a), h1 = glm::dot(n, s1 - a);
    if ((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) {
        if (h0 != h1) {
            const glm::dvec3 x = s0 + (h0 / (h0 - h1)) * (s1 - s0);
            const double u = glm::dot(glm::cross(b - a, x - a), n),
                         v = glm::dot(glm::cross(c - b, x - b), n),
                         w = glm::dot(glm::cross(a - c, x - c), n);
            if (u >= 0.0 && v >= 0.0 && w >= 0.0)
                return 0.0;
        }
    }
    // Otherwise the closest points involve an endpoint or a triangle edge.
    double best = std::min(squared_distance_to_triangle(s0, a, b, c),
                           squared_distance_to_triangle(s1, a, b, c));
    best = std::min(best, squared_distance_segments(s0, s1, a, b));
    best = std::min(best, squared_distance_segments(s0, s1, b, c));
    best = std::min(best, squared_distance_segments(s0, s1, c, a));
    return best;
}

}  // namespace fsdiff
