#include <catch2/catch.hpp>
#include <cmath>

#include "core/pixel_positions.h"
#include "tests/support/stats.h"

using namespace fsdiff;

namespace {

// A value that jumps inside the pixel: 1 below an oblique line (area
// 0.475), like a shadow boundary through an irradiance-plane cell.
double below_line(vec2 p) {
    return static_cast<double>(p.y) < 0.3 + 0.35 * static_cast<double>(p.x) ? 1.0 : 0.0;
}

}  // namespace

TEST_CASE("pixel positions: inside the pixel, and the same for the same seed, pixel and index",
          "[rng]") {
    for (std::uint64_t pixel = 0; pixel < 256; ++pixel) {
        const glm::dvec2 shift = pixel_shift(7, pixel);
        REQUIRE(shift == pixel_shift(7, pixel));
        for (std::uint64_t s : {0ull, 1ull, 63ull, 1000ull, (1ull << 24) - 1})
            for (const float c : {pixel_offset(shift, s).x, pixel_offset(shift, s).y}) {
                REQUIRE(c >= 0.0f);
                REQUIRE(c < 1.0f);
            }
    }
    CHECK(pixel_shift(7, 3) != pixel_shift(8, 3));
    // A shift just below 1 must not round up to 1 in float.
    const vec2 last = pixel_offset({std::nextafter(1.0, 0.0), std::nextafter(1.0, 0.0)}, 0);
    CHECK(last.x < 1.0f);
    CHECK(last.y < 1.0f);
}

TEST_CASE(
    "pixel positions: a pixel's mean is unbiased, with far less noise than independent "
    "positions",
    "[rng]") {
    // Over 4000 pixels (their own shifts) the mean of 64 samples of a jump
    // equals its area; its spread between pixels is about 0.3 of the
    // binomial sqrt(p (1 - p) / 64) that independent positions give
    // (measured 0.30; 1.0 with rng.uniform() positions).
    const int pixels = 4000, n = 64;
    const double area = 0.3 + 0.175;
    RunningStats means;
    for (int px = 0; px < pixels; ++px) {
        const glm::dvec2 shift = pixel_shift(11, static_cast<std::uint64_t>(px));
        double sum = 0;
        for (int s = 0; s < n; ++s)
            sum += below_line(pixel_offset(shift, static_cast<std::uint64_t>(s)));
        means.add(sum / n);
    }
    INFO("mean " << means.mean() << " +- " << means.std_error() << ", spread " << means.std_dev());
    CHECK(t_test(means, area).p_value > 1e-4);
    const double independent = std::sqrt(area * (1.0 - area) / n);
    CHECK(means.std_dev() < 0.45 * independent);
}

TEST_CASE(
    "connection and relay numbers: inside the unit cube, the same for the same seed, pixel "
    "and index",
    "[rng]") {
    for (const std::uint64_t stream : {kChoiceShiftStream, kRelayShiftStream})
        for (std::uint64_t pixel = 0; pixel < 256; ++pixel) {
            const glm::dvec3 shift = shift3(7, pixel, stream);
            REQUIRE(shift == shift3(7, pixel, stream));
            // Their own streams: not the position's shift, nor each other's.
            REQUIRE(glm::dvec2(shift) != pixel_shift(7, pixel));
            REQUIRE(shift3(7, pixel, kChoiceShiftStream) != shift3(7, pixel, kRelayShiftStream));
            for (const glm::dvec3& steps : {kChoiceSteps, kRelaySteps})
                for (std::uint64_t s : {0ull, 1ull, 63ull, 1000ull, (1ull << 24) - 1})
                    for (int i = 0; i < 3; ++i) {
                        const double c = sequence3(shift, steps, s)[i];
                        REQUIRE(c >= 0.0);
                        REQUIRE(c < 1.0);
                    }
        }
    CHECK(shift3(7, 3, kChoiceShiftStream) != shift3(8, 3, kChoiceShiftStream));
    const double below_one = std::nextafter(1.0, 0.0);
    const glm::dvec3 last = sequence3(glm::dvec3(below_one), kChoiceSteps, 0);
    CHECK(last.x < 1.0);
    CHECK(last.z < 1.0);
}

namespace {

// The spread between 4000 pixels of the mean of 64 samples of `value`
// (of a sample's connection and relay numbers), against the binomial
// spread of independent numbers; checks the mean is `integral`.
double spread_over_binomial(double integral,
                            double (*value)(const glm::dvec3& choice, const glm::dvec3& relay)) {
    const int pixels = 4000, n = 64;
    RunningStats means;
    for (int px = 0; px < pixels; ++px) {
        const auto pixel = static_cast<std::uint64_t>(px);
        const glm::dvec3 c = shift3(11, pixel, kChoiceShiftStream);
        const glm::dvec3 r = shift3(11, pixel, kRelayShiftStream);
        double sum = 0;
        for (int s = 0; s < n; ++s) {
            const auto index = static_cast<std::uint64_t>(s);
            sum += value(sequence3(c, kChoiceSteps, index), sequence3(r, kRelaySteps, index));
        }
        means.add(sum / n);
    }
    const double binomial = std::sqrt(integral * (1.0 - integral) / n);
    INFO("mean " << means.mean() << " +- " << means.std_error() << ", spread " << means.std_dev()
                 << " against independent " << binomial);
    CHECK(t_test(means, integral).p_value > 1e-4);
    return means.std_dev() / binomial;
}

}  // namespace

TEST_CASE(
    "connection numbers: a pixel's mean is unbiased, with less noise than independent numbers",
    "[rng]") {
    // Like a connection: the first number picks one of two entries (0.3 /
    // 0.7), the other two place a point whose value jumps along a line
    // (each entry its own). The mean of 64 samples equals the integral
    // 0.3 * 0.475 + 0.7 * 0.3; its spread between pixels is 0.36 of the
    // binomial spread of independent numbers (measured).
    const double connection =
        spread_over_binomial(0.3 * 0.475 + 0.7 * 0.3, [](const glm::dvec3& u, const glm::dvec3&) {
            if (u.x < 0.3)
                return below_line(vec2(static_cast<float>(u.y), static_cast<float>(u.z)));
            return u.z < 0.6 * u.y ? 1.0 : 0.0;
        });
    CHECK(connection < 0.5);
    // A relay's point against the connection's (the second edge's against
    // the first's): were the relay numbers a shifted copy of the
    // connection's, relay.x - choice.x would be one number per pixel and
    // the spread sqrt(p (1 - p)), 8 times the binomial one. Measured 0.74.
    const double joint = spread_over_binomial(
        0.5, [](const glm::dvec3& c, const glm::dvec3& r) { return r.x < c.x ? 1.0 : 0.0; });
    CHECK(joint < 0.9);
}
