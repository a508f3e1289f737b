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
// "Stratified connections"); the draw of the connection's path from its
// second-order relays at its first lobe has three more (dimensions 4-6 of
// R6, a third shift). A camera's first lobe's lit points (light rays
// drawn to lit surfaces, render/integrator.cpp) take theirs from one more
// shift of R3, the k-th of a sample's m at index * m + k, so that the
// pixel's N m points spread over the lights' directions as one sequence
// (the connection's steps: a sample uses one or the other, as its first
// vertex is a surface or a lobe, so with m = 1 a fixed shift between the
// two sequences correlates nothing within a sample).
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
/// The streams of a pixel's shifts of its connection numbers and of its
/// relay numbers (next to it).
constexpr std::uint64_t kChoiceShiftStream = kPixelShiftStream + 1;
constexpr std::uint64_t kRelayShiftStream = kPixelShiftStream + 2;
constexpr std::uint64_t kLitPointShiftStream = kPixelShiftStream + 3;

/// One pixel sample: its raster position (pixel + offset), three numbers
/// in [0, 1)^3 for its sensor's edge connection, three for that
/// connection's path's draw from its relays at its first lobe, and what
/// its lit points' numbers come from (lit_point_numbers): the pixel's
/// shift for them and the sample's index in its pixel.
struct PixelSample {
    vec2 raster{0.0f};
    glm::dvec3 choice{0.0};
    glm::dvec3 relay{0.0};
    glm::dvec3 lit_shift{0.0};
    std::uint64_t index = 0;
};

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

/// The pixel's random shift of three numbers from stream `stream`
/// (kChoiceShiftStream, kRelayShiftStream) under seed `seed`.
inline glm::dvec3 shift3(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
    Rng rng = Rng::for_sample(seed, pixel, stream);
    const double a = rng.uniform_double();
    const double b = rng.uniform_double();
    return {a, b, rng.uniform_double()};
}

/// The connection numbers' sequence: R3, 1 / g^i for i = 1, 2, 3, g the
/// real root of g^4 = g + 1.
constexpr double kR3 = 1.22074408460575947536;
constexpr glm::dvec3 kChoiceSteps(1.0 / kR3, 1.0 / (kR3 * kR3), 1.0 / (kR3 * kR3 * kR3));
/// The relay numbers' sequence: dimensions 4 to 6 of R6, 1 / g^i for
/// i = 4, 5, 6, g the real root of g^7 = g + 1 (not a shifted copy of the
/// connection's: with one, the second edge's point moved in step with the
/// first's, docs/DIFFRACTION.md).
constexpr double kR6 = 1.1127756842787055;
constexpr double kR6_4 = kR6 * kR6 * kR6 * kR6;
constexpr glm::dvec3 kRelaySteps(1.0 / kR6_4, 1.0 / (kR6_4 * kR6), 1.0 / (kR6_4 * kR6 * kR6));

/// The pixel's random shift of its positions under user seed `seed`: the
/// first two numbers of its stream.
inline glm::dvec2 pixel_shift(std::uint64_t seed, std::uint64_t pixel) {
    return glm::dvec2(shift3(seed, pixel, kPixelShiftStream));
}

/// Sample `index`'s point frac(shift + index * steps) of a shifted
/// sequence, [0, 1)^3.
inline glm::dvec3 sequence3(glm::dvec3 shift, glm::dvec3 steps, std::uint64_t index) {
    const double s = static_cast<double>(index);  // exact to ~1e-9, as above
    const auto frac = [](double v) { return std::min(v - std::floor(v), 0x1.fffffffffffffp-1); };
    return {frac(shift.x + s * steps.x), frac(shift.y + s * steps.y), frac(shift.z + s * steps.z)};
}

/// The three numbers of lit point k of the m that `sample` takes (a light,
/// a direction from it): point index * m + k of R3 under the pixel's
/// lit-point shift.
inline glm::dvec3 lit_point_numbers(const PixelSample& sample, int k, int m) {
    return sequence3(sample.lit_shift, kChoiceSteps,
                     sample.index * static_cast<std::uint64_t>(m) + static_cast<std::uint64_t>(k));
}

}  // namespace fsdiff
