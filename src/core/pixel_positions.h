// Where in its pixel each of a pixel's samples lies: the R2 sequence
// (M. Roberts, "The unreasonable effectiveness of quasirandom sequences",
// 2018: x_s = frac(s / g, s / g^2), g the plastic number, the real root
// of g^3 = g + 1), shifted by a random offset of the pixel's own
// (Cranley-Patterson rotation). Each point is uniform over the pixel, so
// the pixel's mean is unbiased; together a pixel's N points cover it far
// more evenly than N independent ones, for any N and for any prefix of
// them. Where the value jumps inside a pixel (a shadow boundary through
// an irradiance-plane cell, a cell straddling a wall, an edge a camera
// pixel sees) that removes most of the noise independent positions add:
// docs/DESIGN.md, "Pixel filter".
//
// The same holds for the sensor's first choice of direction, its edge
// connection (render/edge_connection.h: which entry, where along the edge,
// how deep into the face): its three numbers are the R3 sequence
// (1 / g3^i, g3 the real root of g^4 = g + 1) with a second random shift
// of the pixel's, so that a pixel's N connections spread over the edges
// and along them in proportion instead of by chance (docs/DESIGN.md,
// "Stratified connections").
//
// Frame: the offset is in raster units, [0, 1)^2 from the pixel's corner.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/math.h"
#include "core/rng.h"

namespace fsdiff {

/// The stream of a pixel's shift: Rng::for_sample(seed, pixel, this). No
/// pixel sample's (indices < kMaxSpp = 2^24) and no camera light path's
/// (render/camera_light_paths.h, 2^32) for any seed.
constexpr std::uint64_t kPixelShiftStream = std::uint64_t{1} << 33;
/// The stream of a pixel's shift of its connection numbers (next to it).
constexpr std::uint64_t kChoiceShiftStream = kPixelShiftStream + 1;

/// One pixel sample: its raster position (pixel + offset) and three
/// numbers in [0, 1)^3 for its sensor's edge connection.
struct PixelSample {
    vec2 raster{0.0f};
    glm::dvec3 choice{0.0};
};

/// The pixel's random shift under user seed `seed`.
inline glm::dvec2 pixel_shift(std::uint64_t seed, std::uint64_t pixel) {
    Rng rng = Rng::for_sample(seed, pixel, kPixelShiftStream);
    const double a = rng.uniform_double();
    return {a, rng.uniform_double()};
}

/// Sample `index`'s offset in its pixel, [0, 1)^2.
inline vec2 pixel_offset(glm::dvec2 shift, std::uint64_t index) {
    constexpr double kG = 1.32471795724474602596;  // plastic number
    constexpr double kA1 = 1.0 / kG, kA2 = 1.0 / (kG * kG);
    // index < 2^24 (kMaxSpp): index * a stays exact to ~1e-9 in a double.
    const double s = static_cast<double>(index);
    const double x = shift.x + s * kA1, y = shift.y + s * kA2;
    // float(frac) can round up to 1.0f: keep the offset below 1.
    const auto frac = [](double v) {
        return std::min(static_cast<float>(v - std::floor(v)), 0x1.fffffep-1f);
    };
    return {frac(x), frac(y)};
}

/// The pixel's random shift of its connection numbers under seed `seed`.
inline glm::dvec3 choice_shift(std::uint64_t seed, std::uint64_t pixel) {
    Rng rng = Rng::for_sample(seed, pixel, kChoiceShiftStream);
    const double a = rng.uniform_double();
    const double b = rng.uniform_double();
    return {a, b, rng.uniform_double()};
}

/// Sample `index`'s connection numbers, [0, 1)^3.
inline glm::dvec3 choice_numbers(glm::dvec3 shift, std::uint64_t index) {
    constexpr double kG = 1.22074408460575947536;  // real root of g^4 = g + 1
    constexpr double kA1 = 1.0 / kG, kA2 = kA1 / kG, kA3 = kA2 / kG;
    const double s = static_cast<double>(index);  // exact to ~1e-9, as above
    const auto frac = [](double v) { return std::min(v - std::floor(v), 0x1.fffffffffffffp-1); };
    return {frac(shift.x + s * kA1), frac(shift.y + s * kA2), frac(shift.z + s * kA3)};
}

}  // namespace fsdiff
