// The exact beam moments over a triangle and the footprint disc
// (src/diffraction/beam_moments.h), against closed forms for the whole disc
// and half disc, and against polar quadrature by rays (an independent
// route: no fans, no edge parametrisation) for triangles inside the disc and
// across its rim.
#include <catch2/catch.hpp>
#include <cmath>

#include "diffraction/beam_moments.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kSigma = 0.02;  // m
constexpr double kRadius = 3 * kSigma;

// The radial integrals from 0 to r of |phi|^2 r, phi r and phi r^3.
struct Radial {
    double power, amplitude, moment;
};
Radial radial(double r) {
    const double y = r * r / (4 * kSigma * kSigma);
    const double norm = 1 / std::sqrt(2 * M_PI * kSigma * kSigma);
    return {(1 - std::exp(-2 * y)) / (2 * M_PI), norm * 2 * kSigma * kSigma * (1 - std::exp(-y)),
            norm * 8 * std::pow(kSigma, 4) * (1 - std::exp(-y) * (1 + y))};
}

// Polar quadrature by rays: along each of n directions theta the triangle
// is an interval [r0, r1] of the ray (intersecting the three half-planes),
// clipped to the disc and integrated in closed form; the rays are summed by
// the midpoint rule in theta, second-order accurate (the integrand has kinks
// where a ray passes a vertex or meets the rim at a corner).
BeamMoments ray_quadrature(const std::array<glm::dvec2, 3>& u, int n) {
    const double orientation =
        (u[1].x - u[0].x) * (u[2].y - u[0].y) - (u[2].x - u[0].x) * (u[1].y - u[0].y) > 0 ? 1 : -1;
    BeamMoments m;
    const double dt = 2 * M_PI / n;
    for (int j = 0; j < n; ++j) {
        const double t = (j + 0.5) * dt;
        const glm::dvec2 dir(std::cos(t), std::sin(t));
        double r0 = 0, r1 = kRadius;
        for (int i = 0; i < 3; ++i) {
            // Inside: orientation * cross(b - a, q - a) >= 0, linear in r.
            const glm::dvec2 a = u[i], e = u[(i + 1) % 3] - u[i];
            const double slope = orientation * (e.x * dir.y - e.y * dir.x);
            const double at0 = orientation * (e.x * -a.y - e.y * -a.x);
            if (slope > 0)
                r0 = std::max(r0, -at0 / slope);
            else if (slope < 0)
                r1 = std::min(r1, -at0 / slope);
            else if (at0 < 0)
                r1 = -1;  // parallel and outside
        }
        if (!(r1 > r0))
            continue;
        const Radial lo = radial(r0), hi = radial(r1);
        m.power += (hi.power - lo.power) * dt;
        m.amplitude += (hi.amplitude - lo.amplitude) * dt;
        const double g = (hi.moment - lo.moment) * dt;
        m.second_moment[0] += g * dir.x * dir.x;
        m.second_moment[1] += g * dir.x * dir.y;
        m.second_moment[2] += g * dir.y * dir.x;
        m.second_moment[3] += g * dir.y * dir.y;
    }
    return m;
}

}  // namespace

TEST_CASE("beam moments: a triangle holding the whole disc, and half of it", "[diffraction]") {
    // The whole disc: 2 pi times the radial integrals (pi for the second
    // moment's diagonal).
    const Radial rim = radial(kRadius);
    const Radial f{2 * M_PI * rim.power, 2 * M_PI * rim.amplitude, M_PI * rim.moment};
    // A triangle of side 40 sigma around the origin, in either orientation.
    const double s = 20 * kSigma;
    std::array<glm::dvec2, 3> big = {glm::dvec2(-s, -s), glm::dvec2(s, -s), glm::dvec2(0, s)};
    for (int flip = 0; flip < 2; ++flip) {
        if (flip)
            std::swap(big[1], big[2]);
        const BeamMoments m = triangle_moments(big, kSigma, kRadius);
        CHECK(m.power == Approx(f.power).epsilon(1e-12));
        CHECK(m.amplitude == Approx(f.amplitude).epsilon(1e-12));
        CHECK(m.second_moment[0] == Approx(f.moment).epsilon(1e-12));
        CHECK(m.second_moment[3] == Approx(f.moment).epsilon(1e-12));
        CHECK(std::abs(m.second_moment[1]) < 1e-12 * f.moment);
    }
    // The half x > 0, with its edge through the beam point.
    const std::array<glm::dvec2, 3> half = {glm::dvec2(0, -s), glm::dvec2(s, 0), glm::dvec2(0, s)};
    const std::array<glm::dvec2, 3> rest = {glm::dvec2(0, -s), glm::dvec2(0, s), glm::dvec2(-s, 0)};
    const BeamMoments h = triangle_moments(half, kSigma, kRadius);
    const BeamMoments other = triangle_moments(rest, kSigma, kRadius);
    CHECK(h.power == Approx(0.5 * f.power).epsilon(1e-12));
    CHECK(h.amplitude == Approx(0.5 * f.amplitude).epsilon(1e-12));
    CHECK(h.second_moment[0] + other.second_moment[0] == Approx(f.moment).epsilon(1e-12));
}

TEST_CASE("beam moments: triangles across the rim against polar quadrature", "[diffraction]") {
    const std::array<std::array<glm::dvec2, 3>, 4> cases = {{
        {glm::dvec2(0.3, -0.6) * kSigma, glm::dvec2(1.7, -0.6) * kSigma,
         glm::dvec2(1.7, 0.7) * kSigma},  // inside
        {glm::dvec2(-1, -1) * kSigma, glm::dvec2(5, 0.5) * kSigma,
         glm::dvec2(0.5, 4) * kSigma},  // two corners outside
        {glm::dvec2(2, -4) * kSigma, glm::dvec2(2.5, 4) * kSigma,
         glm::dvec2(6, 0) * kSigma},  // an edge cutting the rim twice
        {glm::dvec2(1e-9, -8) * kSigma, glm::dvec2(1e-9, 8) * kSigma,
         glm::dvec2(9, 0) * kSigma},  // an edge passing by the beam point
    }};
    for (std::size_t c = 0; c < cases.size(); ++c) {
        const BeamMoments m = triangle_moments(cases[c], kSigma, kRadius);
        const BeamMoments coarse = ray_quadrature(cases[c], 50000);
        const BeamMoments fine = ray_quadrature(cases[c], 200000);
        INFO("triangle " << c << ": power " << m.power << ", quadrature " << fine.power
                         << " (at a quarter of the steps " << coarse.power << ")");
        // The quadrature's error at the finer step: a fifteenth of the
        // difference to the coarser one (second order), with a floor at 1e-9.
        const auto close = [&](double exact, double f, double cr, double scale) {
            return std::abs(exact - f) < std::abs(f - cr) / 15 + 1e-9 * scale;
        };
        CHECK(close(m.power, fine.power, coarse.power, fine.power));
        CHECK(close(m.amplitude, fine.amplitude, coarse.amplitude, fine.amplitude));
        for (int i = 0; i < 4; ++i)
            CHECK(close(m.second_moment[i], fine.second_moment[i], coarse.second_moment[i],
                        fine.second_moment[0] + fine.second_moment[3]));
    }
}

TEST_CASE("beam moments: a meshed face sums to the whole face, shared edges cancelled",
          "[diffraction]") {
    // The square [-1, 2.5] sigma x [-2, 3.5] sigma (across the rim) as two
    // triangles and as an n x n grid of quads; and one triangle twice.
    const double x0 = -1 * kSigma, x1 = 2.5 * kSigma, y0 = -2 * kSigma, y1 = 3.5 * kSigma;
    const auto grid = [&](int n) {
        FaceMoments faces(kSigma, kRadius);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const auto at = [&](int a, int b) {
                    return glm::dvec2(x0 + (x1 - x0) * a / n, y0 + (y1 - y0) * b / n);
                };
                faces.add_triangle({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
                faces.add_triangle({at(i, j), at(i, j + 1), at(i + 1, j + 1)});  // clockwise
            }
        return faces.total();
    };
    const BeamMoments one = grid(1), many = grid(16);
    const BeamMoments rays =
        ray_quadrature({glm::dvec2(x0, y0), glm::dvec2(x1, y0), glm::dvec2(x1, y1)}, 200000);
    CHECK(many.power == Approx(one.power).epsilon(1e-12));
    CHECK(many.amplitude == Approx(one.amplitude).epsilon(1e-12));
    for (int i = 0; i < 4; ++i)
        CHECK(many.second_moment[i] ==
              Approx(one.second_moment[i]).margin(1e-12 * one.second_moment[0]));
    CHECK(one.power > rays.power);  // the square holds more than its half
    FaceMoments twice(kSigma, kRadius);
    const std::array<glm::dvec2, 3> t = {glm::dvec2(x0, y0), glm::dvec2(x1, y0),
                                         glm::dvec2(x1, y1)};
    twice.add_triangle(t);
    twice.add_triangle(t);
    CHECK(twice.total().power == Approx(2 * triangle_moments(t, kSigma, kRadius).power));
    CHECK(triangle_moments(t, kSigma, kRadius).power == Approx(rays.power).epsilon(1e-8));
}
