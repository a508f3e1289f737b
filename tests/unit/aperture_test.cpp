// Aperture construction (src/diffraction/aperture.h): culling, silhouettes,
// orientation, powers, and invariance under moving the whole scene.
#include <catch2/catch.hpp>
#include <cmath>

#include "diffraction/aperture.h"
#include "tests/support/diffraction_shapes.h"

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

// Midpoint rule on the Duffy-collapsed square of every piece (q = u0 +
// b1 (u1 - u0) + b2 (u2 - u0), b1 = u (1 - w), b2 = u w, d^2q = 2 |S| u du dw):
// calls f(q, phi_PL(q), weight) at m^2 points per piece.
template <typename F>
void integrate_pieces(const Aperture& ap, int m, const F& f) {
    for (const ProjectedTriangle& t : ap.triangles)
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) {
                const double u = (i + 0.5) / m, w = (j + 0.5) / m;
                const double b1 = u * (1 - w), b2 = u * w, b0 = 1 - b1 - b2;
                const glm::dvec2 q = b0 * t.u[0] + b1 * t.u[1] + b2 * t.u[2];
                const cdouble phi = b0 * t.phi[0] + b1 * t.phi[1] + b2 * t.phi[2];
                f(q, phi, 2 * t.area * u / (m * m));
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
    // Half the beam's power, less what lies beyond the footprint (pieces
    // wholly outside R_f = 3 sigma are dropped; |phi|^2 beyond it holds
    // e^-4.5 of the power), less the PLA's error (~3 % at edges <= sigma).
    CHECK(ap.power < 0.5);
    CHECK(ap.power > 0.5 * (1 - std::exp(-4.5)) - 0.03);
    // psi(0) = (k / 2 pi) int_{x > 0} phi: the Gaussian phi (variance 2 sigma^2)
    // integrates to 2 sqrt(2 pi sigma^2) over the plane; half of it here,
    // less the part beyond the footprint (up to e^-9/4 of it).
    const double full =
        (2 * M_PI / kLambda) / (2 * M_PI) * std::sqrt(2 * M_PI * kSigma * kSigma) * 2;
    CHECK(ap.psi0.real() < 0.5 * full * 1.03);
    CHECK(ap.psi0.real() > 0.5 * full * (1 - std::exp(-2.25)) * 0.97);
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

TEST_CASE("aperture: power and psi(0) closed forms against quadrature", "[diffraction]") {
    // An offset rectangle. (1) The closed forms S2.32 and B.2 equal the
    // integrals of |phi_PL|^2 and phi_PL over the pieces, by quadrature in
    // barycentric coordinates. (2) As the pieces shrink, the PLA converges
    // to the exact beam: quadrature of phi itself over the rectangle.
    const double x0 = 0.3 * kSigma, x1 = 1.7 * kSigma, y0 = -0.6 * kSigma, y1 = 0.7 * kSigma;
    double exact_power = 0, exact_integral = 0;
    const int n = 400;
    const double dx = (x1 - x0) / n, dy = (y1 - y0) / n;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = x0 + (i + 0.5) * dx, y = y0 + (j + 0.5) * dy;
            const double phi = std::exp(-(x * x + y * y) / (4 * kSigma * kSigma)) /
                               std::sqrt(2 * M_PI * kSigma * kSigma);
            exact_power += phi * phi * dx * dy;
            exact_integral += phi * dx * dy;
        }
    double previous_error = 1.0;
    for (double max_edge : {1.0, 0.5, 0.25, 0.125}) {
        ApertureSettings settings;
        settings.max_edge_over_sigma = max_edge;
        const Aperture ap =
            build_aperture(test::facing_rectangle(x0, x1, y0, y1), beam_at(), settings);
        double pl_power = 0;
        cdouble pl_integral = 0;
        integrate_pieces(ap, 60, [&](glm::dvec2, cdouble phi, double weight) {
            pl_power += std::norm(phi) * weight;
            pl_integral += phi * weight;
        });
        INFO("max edge " << max_edge << " sigma: " << ap.triangles.size() << " pieces");
        CHECK(ap.power == Approx(pl_power).epsilon(1e-3));  // midpoint rule error ~1/m^2
        CHECK(std::abs(ap.psi0 - ap.k / (2 * M_PI) * pl_integral) < 1e-3 * std::abs(ap.psi0));
        const double error = std::abs(ap.power - exact_power) / exact_power;
        INFO("PLA power error " << error);
        CHECK(error < previous_error);  // converges with subdivision
        previous_error = error;
    }
    CHECK(previous_error < 0.005);
}

namespace {
// (k / 2 pi) int phi_PL exp(-i k xi.q) over the aperture's pieces, by
// quadrature on the Duffy-collapsed square: the PLA field itself, with
// nothing dropped.
cdouble pla_field(const Aperture& ap, glm::dvec2 xi, int m = 40) {
    cdouble sum = 0;
    integrate_pieces(ap, m, [&](glm::dvec2 q, cdouble phi, double weight) {
        const double phase = -ap.k * glm::dot(xi, q);
        sum += phi * cdouble(std::cos(phase), std::sin(phase)) * weight;
    });
    return ap.k / (2 * M_PI) * sum;
}
}  // namespace

TEST_CASE("aperture: second moment and the 0th-order peak's curvature", "[diffraction]") {
    SECTION("M against quadrature, offset rectangle with a depth phase") {
        // Tilt the plate slightly so amplitudes are complex.
        auto tris = test::facing_rectangle(0.3 * kSigma, 1.7 * kSigma, -0.6 * kSigma, 0.7 * kSigma);
        for (auto& t : tris)
            for (auto& v : t.v)
                v.z += 0.004 * v.y;
        const Aperture ap = build_aperture(tris, beam_at());
        std::array<cdouble, 4> m{};
        integrate_pieces(ap, 60, [&](glm::dvec2 q, cdouble phi, double weight) {
            m[0] += phi * weight * (q.x * q.x);
            m[1] += phi * weight * (q.x * q.y);
            m[2] += phi * weight * (q.y * q.x);
            m[3] += phi * weight * (q.y * q.y);
        });
        for (int i = 0; i < 4; ++i) {
            INFO("component " << i);
            CHECK(std::abs(ap.second_moment[i] - m[i]) < 1e-3 * std::abs(m[0]));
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
            return std::norm(pla_field(ap, glm::dvec2(x, y)));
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
        // The diagonal that splits the square breaks the PLA's symmetry a
        // little: a small cross term, the same in both.
        CHECK(ap.inverse_peak_covariance[1] ==
              Approx(-hxy / i0).margin(1e-4 * ap.inverse_peak_covariance[0]));
        CHECK(ap.inverse_peak_covariance[2] ==
              Approx(ap.inverse_peak_covariance[1]).epsilon(1e-12));
    }
}
