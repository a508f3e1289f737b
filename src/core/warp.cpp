#include "core/warp.h"

namespace fsdiff {

vec2 square_to_disk(vec2 u) {
    const vec2 o = 2.0f * u - vec2(1.0f);
    if (o.x == 0.0f && o.y == 0.0f)
        return vec2(0.0f);
    float r, theta;
    if (std::abs(o.x) > std::abs(o.y)) {
        r = o.x;
        theta = (kPi / 4.0f) * (o.y / o.x);
    } else {
        r = o.y;
        theta = kPi / 2.0f - (kPi / 4.0f) * (o.x / o.y);
    }
    return r * vec2(std::cos(theta), std::sin(theta));
}

vec3 square_to_cosine_hemisphere(vec2 u) {
    const vec2 d = square_to_disk(u);
    return vec3(d.x, d.y, safe_sqrt(1.0f - d.x * d.x - d.y * d.y));
}

vec3 square_to_uniform_sphere(vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = safe_sqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return vec3(r * std::cos(phi), r * std::sin(phi), z);
}

vec2 square_to_triangle(vec2 u) {
    // Area-preserving split of the square (Heitz 2019, "A Low-Distortion Map
    // Between Triangle and Square"): no sqrt, low distortion.
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2.0f;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0f;
        b0 = u.x - b1;
    }
    return vec2(b0, b1);
}

}  // namespace fsdiff
