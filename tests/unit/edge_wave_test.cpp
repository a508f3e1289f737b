// Edge-diffracted waves (src/diffraction/edge_wave.h) against independent
// computations: a cancellation-free integral form of (cos - sinc)/x in long
// double, the naive products in long double, the line integral S2.11
// evaluated by quadrature, and the exact transform of a uniformly lit
// triangle (where the edge sum has no approximation at all).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "diffraction/edge_wave.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;
using ld = long double;

namespace {

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), long double.
void gauss_legendre(int n, std::vector<ld>& x, std::vector<ld>& w) {
    x.resize(static_cast<std::size_t>(n));
    w.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        ld z = std::cos(3.14159265358979323846L * (i + 0.75L) / (n + 0.5L)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            ld p0 = 1, p1 = z;
            for (int k = 2; k <= n; ++k) {
                const ld p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            const ld dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-19L)
                break;
        }
        x[static_cast<std::size_t>(i)] = z;
        w[static_cast<std::size_t>(i)] = 2 / ((1 - z * z) * dp * dp);
    }
}

// (cos(x/2) - sinc(x/2)) / x = -1/2 int_0^1 t sin(x t / 2) dt (integration by
// parts of sinc(y) = int_0^1 cos(y t) dt): no cancellation for small x.
ld reference_cms(ld x) {
    if (std::abs(x) > 8) {
        const ld y = x / 2;
        return (std::cos(y) - std::sin(y) / y) / x;
    }
    static std::vector<ld> gx, gw;
    if (gx.empty())
        gauss_legendre(40, gx, gw);
    ld sum = 0;
    for (std::size_t i = 0; i < gx.size(); ++i) {
        const ld t = (gx[i] + 1) / 2;
        sum += gw[i] / 2 * t * std::sin(x * t / 2);
    }
    return -sum / 2;
}

ld reference_sinc(ld x) {
    return x == 0 ? 1 : std::sin(x) / x;
}

constexpr ld kTwoPiL = 6.283185307179586476925286766559L;

}  // namespace

TEST_CASE("edge wave: (cos - sinc)/x and sinc against long double, 1e-8 to 1e6", "[diffraction]") {
    for (double mag = 1e-8; mag <= 1e6; mag *= 1.37) {
        for (double x : {mag, -mag}) {
            const ld ref = reference_cms(x);
            INFO("x = " << x);
            REQUIRE(std::isfinite(cos_minus_sinc_over_x(x)));
            // Relative where the value is not tiny against its envelope 1/|x|.
            const ld scale = std::max(std::abs(ref), 1e-3L / std::max(1.0L, std::abs(ld(x))));
            CHECK(std::abs(cos_minus_sinc_over_x(x) - ref) / scale < 1e-12L);
            CHECK(std::abs(sinc(x) - reference_sinc(x)) < 1e-15L);
        }
    }
    CHECK(cos_minus_sinc_over_x(0.0) == 0.0);
    CHECK(cos_minus_sinc_over_x(-0.0) == 0.0);
    CHECK(sinc(0.0) == 1.0);
}

TEST_CASE("edge wave: masked alphas are finite and match long double products", "[diffraction]") {
    const double angles[] = {0.0, 0.3, M_PI / 2, 2.0, M_PI, -M_PI / 2, -0.7, 1e-9, M_PI / 2 + 1e-9};
    for (double r = 1e-8; r <= 1e6; r *= 1.61) {
        for (double phi : angles) {
            for (double scale : {1.0, 4.0}) {
                const double zx = r * std::cos(phi), zy = r * std::sin(phi);
                const MaskedAlphas m = masked_alphas(zx, zy, scale);
                REQUIRE(std::isfinite(m.alpha1));
                REQUIRE(std::isfinite(m.alpha2));
                // In long double, r >= 1e-8 leaves no 0 * inf: the naive form is exact enough.
                const ld lr2 = ld(zx) * zx + ld(zy) * zy;
                const ld mask = std::sqrt(-std::expm1(-ld(scale) * scale * lr2 / 6));
                const ld a1 = mask * zy / (kTwoPiL * lr2) * reference_cms(zx);
                const ld a2 = mask * zy / (kTwoPiL * lr2) * reference_sinc(ld(zx) / 2);
                // Envelope of both: mask / (2 pi r) (|zeta_y| / r <= 1).
                const ld envelope = mask / (kTwoPiL * std::sqrt(lr2));
                INFO("r " << r << " phi " << phi << " scale " << scale);
                CHECK(std::abs(m.alpha1 - a1) / envelope < 1e-11L);
                CHECK(std::abs(m.alpha2 - a2) / envelope < 1e-11L);
            }
        }
    }
}

TEST_CASE("edge wave: the hard points zeta = 0, zeta_x = 0, zeta_y = 0, negative zeros",
          "[diffraction]") {
    for (double zx : {0.0, -0.0})
        for (double zy : {0.0, -0.0}) {
            const MaskedAlphas m = masked_alphas(zx, zy);
            CHECK(m.alpha1 == 0.0);
            CHECK(m.alpha2 == 0.0);
        }
    // Across zeta_x = 0 the functions are continuous (a step of 1e-7 |zeta|
    // changes them by at most ~1e-7 relative: a jump would be O(1)).
    for (double zy : {1e-8, 0.5, 3.0, 1e4}) {
        const MaskedAlphas at = masked_alphas(0.0, zy), plus = masked_alphas(1e-7 * zy, zy),
                           minus = masked_alphas(-1e-7 * zy, zy);
        CHECK(std::abs(at.alpha1 - plus.alpha1) <=
              1e-9 * zy);  // Lipschitz: |alpha1| <= |zeta_x| / 100
        CHECK(std::abs(at.alpha1 - minus.alpha1) <= 1e-9 * zy);
        CHECK(at.alpha2 == Approx(plus.alpha2).epsilon(1e-6));
        CHECK(at.alpha2 == Approx(minus.alpha2).epsilon(1e-6));
    }
    // zeta_y = 0 (directions along the edge): both vanish.
    for (double zx : {1e-8, 2.0, 1e5}) {
        CHECK(masked_alphas(zx, 0.0).alpha1 == 0.0);
        CHECK(masked_alphas(zx, 0.0).alpha2 == 0.0);
    }
    // Near zeta = 0 the masked alpha2 stays bounded (~ 1 / (2 pi sqrt 6)).
    CHECK(std::abs(masked_alphas(0.0, 1e-300).alpha2) ==
          Approx(1.0 / (2.0 * M_PI * std::sqrt(6.0))).epsilon(1e-9));
}

TEST_CASE("edge wave: closed form equals the line integral S2.11 by quadrature", "[diffraction]") {
    const double lambda = 500e-9, k = 2 * M_PI / lambda, sigma = 25 * lambda;
    EdgePiece edge;
    edge.v = {0.3 * sigma, -0.2 * sigma};
    edge.e = {0.6 * sigma, 0.45 * sigma};
    edge.a = cdouble(1.3, 0.4);
    edge.b = cdouble(-0.2, 0.9);
    edge.mask_length = glm::length(edge.e);
    std::vector<ld> gx, gw;
    gauss_legendre(400, gx, gw);
    const double len = glm::length(edge.e);
    const glm::dvec2 m(edge.e.y / len, -edge.e.x / len);
    for (double xx : {-0.2, -0.03, 0.004, 0.05, 0.17})
        for (double xy : {-0.11, -0.002, 0.03, 0.21}) {
            const glm::dvec2 xi(xx, xy);
            // psi_j = i |e| (m.xi) / (2 pi |xi|^2) int_{-1/2}^{1/2} phi_PL(s) exp(-i k xi.(v + s
            // e)) ds
            std::complex<ld> integral = 0;
            for (std::size_t i = 0; i < gx.size(); ++i) {
                const ld s = gx[i] / 2;
                const std::complex<ld> amp =
                    (s + 0.5L) * std::complex<ld>(edge.b) + (0.5L - s) * std::complex<ld>(edge.a);
                const ld phase = -ld(k) * (ld(xi.x) * (edge.v.x + s * edge.e.x) +
                                           ld(xi.y) * (edge.v.y + s * edge.e.y));
                integral += gw[i] / 2 * amp * std::complex<ld>(std::cos(phase), std::sin(phase));
            }
            const ld xi2 = ld(xi.x) * xi.x + ld(xi.y) * xi.y;
            const std::complex<ld> psi =
                std::complex<ld>(0, 1) * ld(len) * ld(glm::dot(m, xi)) / (kTwoPiL * xi2) * integral;
            const cdouble closed = edge_wave(edge, xi, k, false);
            INFO("xi " << xx << ", " << xy << ": closed " << closed << " quadrature "
                       << std::complex<double>(psi));
            CHECK(std::abs(std::complex<ld>(closed) - psi) < 1e-9L * std::abs(psi) + 1e-12L);
            // And the masked wave is the unmasked one times sqrt(1 - chi).
            const double mask = std::sqrt(-std::expm1(-k * k * len * len * glm::dot(xi, xi) / 6.0));
            CHECK(std::abs(edge_wave(edge, xi, k) - mask * closed) <
                  1e-10 * std::abs(closed) + 1e-14);
        }
}

TEST_CASE("edge wave: edges of a uniformly lit triangle sum to its exact transform",
          "[diffraction]") {
    // With constant amplitude, the term S2.9 drops is zero, so the sum of the
    // three unmasked edge waves equals (k / 2 pi) int_T exp(-i k xi.q) d^2q.
    const double lambda = 1e-3, k = 2 * M_PI / lambda;
    const glm::dvec2 p0(0.0, 0.0), p1(0.02, 0.003), p2(0.006, 0.017);  // counter-clockwise
    const cdouble amp(0.7, -0.3);
    std::vector<EdgePiece> edges;
    const glm::dvec2 verts[3] = {p0, p1, p2};
    for (int i = 0; i < 3; ++i) {
        // Counter-clockwise boundary: the outward normal (e_y, -e_x) points right of e.
        EdgePiece e;
        e.e = verts[(i + 1) % 3] - verts[i];
        e.v = 0.5 * (verts[(i + 1) % 3] + verts[i]);
        e.a = e.b = amp;
        e.mask_length = glm::length(e.e);
        edges.push_back(e);
    }
    std::vector<ld> gx, gw;
    gauss_legendre(160, gx, gw);
    for (double xx : {-0.1, 0.013, 0.08})
        for (double xy : {-0.05, 0.021, 0.12}) {
            const glm::dvec2 xi(xx, xy);
            cdouble sum = 0;
            for (const auto& e : edges)
                sum += edge_wave(e, xi, k, false);
            // Exact integral over the triangle: Duffy map of the unit square.
            std::complex<ld> integral = 0;
            const ld area2 =
                std::abs((p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y));
            for (std::size_t i = 0; i < gx.size(); ++i)
                for (std::size_t j = 0; j < gx.size(); ++j) {
                    const ld u = (gx[i] + 1) / 2, w = (gx[j] + 1) / 2;
                    const ld b1 = u * (1 - w), b2 = u * w;  // Jacobian u
                    const ld qx = p0.x + b1 * (p1.x - p0.x) + b2 * (p2.x - p0.x);
                    const ld qy = p0.y + b1 * (p1.y - p0.y) + b2 * (p2.y - p0.y);
                    const ld phase = -ld(k) * (ld(xi.x) * qx + ld(xi.y) * qy);
                    integral += gw[i] * gw[j] / 4 * u * area2 *
                                std::complex<ld>(std::cos(phase), std::sin(phase));
                }
            const std::complex<ld> exact = ld(k) / kTwoPiL * std::complex<ld>(amp) * integral;
            INFO("xi " << xx << ", " << xy);
            CHECK(std::abs(std::complex<ld>(sum) - exact) < 1e-9L * std::abs(exact) + 1e-12L);
        }
}

TEST_CASE("edge wave: reversing an edge reverses its wave", "[diffraction]") {
    EdgePiece e;
    e.v = {0.01, -0.02};
    e.e = {0.03, 0.01};
    e.a = cdouble(1, 2);
    e.b = cdouble(-0.5, 0.1);
    e.mask_length = glm::length(e.e);
    EdgePiece r = e;
    r.e = -e.e;
    std::swap(r.a, r.b);
    for (double xx : {-0.3, 0.01, 0.2})
        for (double xy : {-0.1, 0.05}) {
            const glm::dvec2 xi(xx, xy);
            CHECK(std::abs(edge_wave(e, xi, 1e4) + edge_wave(r, xi, 1e4)) <
                  1e-12 * std::abs(edge_wave(e, xi, 1e4)));
        }
}
