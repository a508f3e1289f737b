// Basic math types and helpers used everywhere (GLM, single precision).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace fsdiff {

using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using dvec3 = glm::dvec3;
using mat3 = glm::mat3;
using mat4 = glm::mat4;
using dmat4 = glm::dmat4;

/// RGB triple of a radiometric quantity; the unit depends on the context.
using Spectrum = glm::vec3;

// The project's one definition of pi, in float (shading) and in double
// (the diffraction code, whose phases need double).
constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr double kPiD = 3.14159265358979323846;
constexpr double kTwoPiD = 2.0 * kPiD;
constexpr double kInvPiD = 1.0 / kPiD;
constexpr float kInvTwoPi = static_cast<float>(1.0 / kTwoPiD);

inline float sqr(float x) {
    return x * x;
}
inline float safe_sqrt(float x) {
    return std::sqrt(std::max(0.0f, x));
}
inline float clamp01(float x) {
    return std::min(1.0f, std::max(0.0f, x));
}
inline float max_component(const vec3& v) {
    return std::max(v.x, std::max(v.y, v.z));
}
/// The mean of the channels, in double (finite inputs; NaN otherwise).
inline double channel_mean(const Spectrum& s) {
    return (static_cast<double>(s.x) + static_cast<double>(s.y) + static_cast<double>(s.z)) / 3.0;
}
inline float luminance(const Spectrum& s) {
    return 0.2126f * s.x + 0.7152f * s.y + 0.0722f * s.z;
}
inline bool is_black(const Spectrum& s) {
    return s.x == 0.0f && s.y == 0.0f && s.z == 0.0f;
}
inline bool is_finite(const vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
/// Adds the channel mean of s to sum when s is finite (the samples a
/// render drops are not counted either).
inline void add_finite_mean(double& sum, const Spectrum& s) {
    if (is_finite(s))
        sum += channel_mean(s);
}

/// Power heuristic (beta = 2) weight of a strategy with density pf against
/// one with density pg; both densities in the same measure.
inline float power_heuristic(float pf, float pg) {
    const float f = pf * pf, g = pg * pg;
    if (std::isinf(f))
        return 1.0f;
    return f + g > 0.0f ? f / (f + g) : 0.0f;
}

}  // namespace fsdiff
