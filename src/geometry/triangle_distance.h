// Distances between points and triangles, in double precision (m), for
// the exact triangle-ball test of the diffraction footprint.
#pragma once

#include <glm/glm.hpp>

namespace fsdiff {

/// Squared distance (m^2) from p to the closest point of the triangle
/// (a, b, c), degenerate triangles included (Ericson, Real-Time Collision
/// Detection, 5.1.5).
double squared_distance_to_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                    const glm::dvec3& c);

/// Squared distance (m^2) from p to the segment [a, b] (a point if a == b).
double squared_distance_to_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b);

/// Squared distance (m^2) between the segments [p0, p1] and [q0, q1]
/// (Ericson 5.1.9; degenerate segments included).
double squared_distance_segments(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                                 const glm::dvec3& q1);

/// Squared distance (m^2) between the segment [s0, s1] and the triangle (a, b, c).
double squared_distance_segment_triangle(const glm::dvec3& s0, const glm::dvec3& s1,
                                         const glm::dvec3& a, const glm::dvec3& b,
                                         const glm::dvec3& c);

}  // namespace fsdiff
