// Aperture construction (src/diffraction/aperture.h): culling, silhouettes,
// orientation, powers, and invariance under moving the whole scene.
#include <catch2/catch.hpp>
#include <cmath>

#include "diffraction/aperture.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/gauss_legendre.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9;
constexpr double kSigma = 25 * kLambda;

Beam beam_at(const glm::dvec3& p = glm::dvec3(0.0)) {
    Beam beam;
    beam.p = p;
    beam.d = glm::dvec3(0, 0, 1);
    beam.wavelength_m = kLambda;
    beam.sigma_m = kSigma;
    return beam;
}

// Gauss-Legendre (20 x 20 points) on the Duffy-collapsed square of every
// projected face (q = u0 + b1 (u1 - u0) + b2 (u2 - u0), b1 = u (1 - w),
// b2 = u w, d^2q = 2 |S| u du dw), of the exact beam amplitude: calls
// f(q, phi(q), weight). The faces of these tests lie inside the footprint
// disc, and the integrand is smooth there, so the rule is exact to ~1e-12.
template <typename F>
void integrate_faces(const Aperture& ap, const F& f) {
    const test::GaussRule& rule = test::gauss_rule(20);
    const std::vector<double>&x = rule.x, &wx = rule.w;
    for (const ProjectedTriangle& t : ap.triangles)
        for (std::size_t i = 0; i < x.size(); ++i)
            for (std::size_t j = 0; j < x.size(); ++j) {
                const double u = x[i], w = x[j];
                const double b1 = u * (1 - w), b2 = u * w, b0 = 1 - b1 - b2;
                const glm::dvec2 q = b0 * t.u[0] + b1 * t.u[1] + b2 * t.u[2];
                const double phi = std::exp(-glm::dot(q, q) / (4 * kSigma * kSigma)) /
                                   std::sqrt(2 * M_PI * kSigma * kSigma);
                f(q, phi, 2 * t.area * u * wx[i] * wx[j]);
            }
}

}  // namespace

TEST_CASE("aperture: a plate covering the whole footprint has no lobe", "[diffraction]") {
    const Aperture ap = build_aperture(
        test::facing_rectangle(-5 * kSigma, 5 * kSigma, -5 * kSigma, 5 * kSigma), beam_at());
    CHECK(ap.empty());
    CHECK(ap.power == 0.0);
    // Nothing in the footprint at all: also empty.
    CHECK(build_aperture(test::facing_rectangle(10 * kSigma, 12 * kSigma, 0, kSigma), beam_at())
              .empty());
    CHECK(lobe_density_xi(ap, glm::dvec2(0.1, 0.0)) == 0.0);
}

TEST_CASE("aperture: half plane through the beam centre", "[diffraction]") {
    const Aperture ap =
        build_aperture(test::facing_rectangle(0.0, 6 * kSigma, -6 * kSigma, 6 * kSigma), beam_at());
    REQUIRE_FALSE(ap.empty());
    // Only the edge x = 0 lies in the footprint; every piece of it has
    // outward normal -x and carries the mask of the lit part of the whole
    // edge: its chord through the footprint disc, 2 R_f = 6 sigma (the edge
    // itself is 12 sigma long).
    for (const EdgePiece& e : ap.edges) {
        CHECK(std::abs(e.v.x) < 1e-15);
        const glm::dvec2 m(e.e.y, -e.e.x);
        CHECK(m.x < 0.0);
        CHECK(e.mask_length == Approx(6 * kSigma));
        CHECK(glm::length(e.e) <= kSigma * (1 + 1e-12));
    }
    // Half the beam's power within R_f + sigma = 4 sigma (|phi|^2 beyond it
    // holds e^-8 of the power).
    CHECK(ap.power == Approx(0.5 * (1 - std::exp(-8.0))).epsilon(1e-12));
    // psi(0) = (k / 2 pi) int_{x > 0, |q| < 4 sigma} phi: the Gaussian phi
    // (variance 2 sigma^2) integrates to 2 sqrt(2 pi sigma^2) (1 - e^-4)
    // over that disc; half of it here.
    const double disc = (2 * M_PI / kLambda) / (2 * M_PI) * std::sqrt(2 * M_PI * kSigma * kSigma) *
                        2 * (1 - std::exp(-4.0));
    CHECK(ap.psi0.real() == Approx(0.5 * disc).epsilon(1e-12));
    CHECK(std::abs(ap.psi0.imag()) < 1e-9 * ap.psi0.real());
}

TEST_CASE("aperture: the lobe does not depend on where the scene is, or how triangles are listed",
          "[diffraction]") {
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, y0 = -0.6 * kSigma, y1 = 0.7 * kSigma;
    const Aperture here = build_aperture(test::facing_rectangle(x0, x1, y0, y1), beam_at());
    const glm::dvec3 far(1e4, -2e4, 3e3);
    const Aperture there =
        build_aperture(test::facing_rectangle(x0, x1, y0, y1, far), beam_at(far));
    // The same plate with its triangles' vertices rotated and the list reversed.
    auto shuffled = test::facing_rectangle(x0, x1, y0, y1);
    std::reverse(shuffled.begin(), shuffled.end());
    for (auto& t : shuffled) {
        std::rotate(t.v.begin(), t.v.begin() + 1, t.v.end());
        std::rotate(t.neighbour_normal.begin(), t.neighbour_normal.begin() + 1,
                    t.neighbour_normal.end());
    }
    const Aperture other = build_aperture(shuffled, beam_at());
    REQUIRE_FALSE(here.empty());
    // Coordinates near 1e4 m round to ~2e-12 m, 1.5e-7 of sigma.
    CHECK(there.power == Approx(here.power).epsilon(1e-6));
    CHECK(other.power == Approx(here.power).epsilon(1e-12));
    for (double xx : {-0.05, -0.004, 0.0, 0.01, 0.2})
        for (double xy : {-0.1, 0.003, 0.07}) {
            const glm::dvec2 xi(xx, xy);
            const double g = lobe_density_xi(here, xi);
            INFO("xi " << xx << ", " << xy);
            REQUIRE(std::isfinite(g));
            // 1e4 m in double leaves ~2e-12 m of rounding: a phase error of ~3e-5 rad.
            CHECK(lobe_density_xi(there, xi) == Approx(g).epsilon(1e-4).margin(1e-12));
            CHECK(lobe_density_xi(other, xi) == Approx(g).epsilon(1e-10).margin(1e-15));
        }
}

TEST_CASE("aperture: back faces, degenerate and non-finite triangles are ignored",
          "[diffraction]") {
    auto tris = test::facing_rectangle(0.2 * kSigma, 1.2 * kSigma, -0.5 * kSigma, 0.5 * kSigma);
    const Aperture base = build_aperture(tris, beam_at());
    auto more = tris;
    FootprintTriangle back = tris[0];
    std::swap(back.v[1], back.v[2]);  // reversed winding: faces away from the beam
    more.push_back(back);
    FootprintTriangle flat{{glm::dvec3(0), glm::dvec3(kSigma, 0, 0), glm::dvec3(2 * kSigma, 0, 0)},
                           {}};
    more.push_back(flat);
    FootprintTriangle bad{{glm::dvec3(0), glm::dvec3(NAN, 0, 0), glm::dvec3(0, kSigma, 0)}, {}};
    more.push_back(bad);
    const Aperture with = build_aperture(more, beam_at());
    CHECK(with.edges.size() == base.edges.size());
    CHECK(with.power == Approx(base.power).epsilon(1e-14));
}

TEST_CASE("aperture: power and psi(0) are the exact integrals of the beam", "[diffraction]") {
    // An offset rectangle inside the footprint: P_A and psi(0) are the
    // integrals of |phi|^2 and phi over it (not of the PLA), whatever the
    // edge pieces' length.
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, y0 = -0.6 * kSigma, y1 = 0.7 * kSigma;
    for (double max_edge : {1.0, 0.25}) {
        ApertureSettings settings;
        settings.max_edge_over_sigma = max_edge;
        const Aperture ap =
            build_aperture(test::facing_rectangle(x0, x1, y0, y1), beam_at(), settings);
        double power = 0, integral = 0;
        integrate_faces(ap, [&](glm::dvec2, double phi, double weight) {
            power += phi * phi * weight;
            integral += phi * weight;
        });
        INFO("max edge " << max_edge << " sigma");
        CHECK(ap.triangles.size() == 2);  // faces are not subdivided
        CHECK(ap.power == Approx(power).epsilon(1e-10));
        CHECK(std::abs(ap.psi0 - ap.k / (2 * M_PI) * integral) < 1e-10 * std::abs(ap.psi0));
    }
}

namespace {
// (k / 2 pi) int phi exp(-i k xi.q) over the aperture's faces, by quadrature:
// the exact field of the obstacle, with nothing dropped.
cdouble exact_field(const Aperture& ap, glm::dvec2 xi) {
    cdouble sum = 0;
    integrate_faces(ap, [&](glm::dvec2 q, double phi, double weight) {
        const double phase = -ap.k * glm::dot(xi, q);
        sum += phi * cdouble(std::cos(phase), std::sin(phase)) * weight;
    });
    return ap.k / (2 * M_PI) * sum;
}
}  // namespace

TEST_CASE("aperture: second moment and the 0th-order peak's curvature", "[diffraction]") {
    SECTION("M against quadrature, offset rectangle") {
        const Aperture ap = build_aperture(
            test::facing_rectangle(0.3 * kSigma, 1.7 * kSigma, -0.6 * kSigma, 0.7 * kSigma),
            beam_at());
        std::array<double, 4> m{};
        integrate_faces(ap, [&](glm::dvec2 q, double phi, double weight) {
            m[0] += phi * weight * (q.x * q.x);
            m[1] += phi * weight * (q.x * q.y);
            m[2] += phi * weight * (q.y * q.x);
            m[3] += phi * weight * (q.y * q.y);
        });
        for (int i = 0; i < 4; ++i) {
            INFO("component " << i);
            CHECK(std::abs(ap.second_moment[i] - m[i]) < 1e-10 * std::abs(m[0]));
        }
    }
    SECTION("Sigma0^-1 against the numerical Hessian of |psi|^2 at 0, centred square") {
        // Centred, real amplitudes, point-symmetric: grad psi(0) = 0, so B.3's
        // approximation is exact.
        const Aperture ap = build_aperture(
            test::facing_rectangle(-0.8 * kSigma, 0.8 * kSigma, -0.8 * kSigma, 0.8 * kSigma),
            beam_at());
        const double h = 2e-4;
        auto intensity = [&](double x, double y) {
            return std::norm(exact_field(ap, glm::dvec2(x, y)));
        };
        const double i0 = intensity(0, 0);
        const double hxx = (intensity(h, 0) - 2 * i0 + intensity(-h, 0)) / (h * h);
        const double hyy = (intensity(0, h) - 2 * i0 + intensity(0, -h)) / (h * h);
        const double hxy =
            (intensity(h, h) - intensity(h, -h) - intensity(-h, h) + intensity(-h, -h)) /
            (4 * h * h);
        CHECK(std::norm(ap.psi0) == Approx(i0).epsilon(1e-4));
        CHECK(ap.inverse_peak_covariance[0] == Approx(-hxx / i0).epsilon(1e-3));
        CHECK(ap.inverse_peak_covariance[3] == Approx(-hyy / i0).epsilon(1e-3));
        // The square is symmetric in x and y: no cross term in either.
        CHECK(ap.inverse_peak_covariance[1] ==
              Approx(-hxy / i0).margin(1e-6 * ap.inverse_peak_covariance[0]));
        CHECK(ap.inverse_peak_covariance[2] ==
              Approx(ap.inverse_peak_covariance[1]).epsilon(1e-12));
    }
}
