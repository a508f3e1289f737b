// Proves the independent Fraunhofer reference (tests/support/
// fraunhofer_reference.h) right, so that tests of the edge-wave lobe can
// trust it: the Faddeeva function against independent long-double
// computations, the quadrature against the closed form for rectangles,
// Plancherel's theorem for the normalisation, the depth phase of a tilted
// plate, and the handling of frames, back faces and world coordinates.
#include "tests/support/fraunhofer_reference.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

namespace {

using fsdiff::test::faddeeva_w;
using fsdiff::test::make_reference_aperture;
using fsdiff::test::psi;
using fsdiff::test::psi_rectangle;
using fsdiff::test::psi_with_error;
using fsdiff::test::QuadratureOptions;
using fsdiff::test::ReferenceAperture;
using fsdiff::test::ReferenceTriangle;
using cd = std::complex<double>;
using cld = std::complex<long double>;

constexpr double kPi = 3.14159265358979323846;
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// ------------------------------------------------ long-double references

struct RuleLD {
    std::vector<long double> x, w;  // Gauss-Legendre on [-1, 1]
};

RuleLD gauss_legendre_ld(int n) {
    RuleLD r;
    for (int i = 0; i < n; ++i) {
        long double x = std::cos(kPiL * (i + 0.75L) / (n + 0.5L));
        long double p0 = 1, p1 = x, dp = 1;
        for (int it = 0; it < 100; ++it) {
            p0 = 1;
            p1 = x;
            for (int j = 2; j <= n; ++j) {
                const long double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const long double dx = p1 / dp;
            x -= dx;
            if (std::fabs(dx) < 1e-19L) {
                break;
            }
        }
        r.x.push_back(x);
        r.w.push_back(2 / ((1 - x * x) * dp * dp));
    }
    return r;
}

const RuleLD& rule20() {
    static const RuleLD r = gauss_legendre_ld(20);
    return r;
}

// w(z) = (1/sqrt(pi)) int_0^inf exp(-t^2/4 + i z t) dt, valid for every z
// (complete the square: the integral is e^{-z^2} 2 int_{-iz}^inf e^{-u^2} du).
// Composite 20-point Gauss-Legendre in long double, panels finer than the
// oscillation. In the lower half plane the integrand grows to e^{Im(z)^2}
// before it decays, so cancellation limits this to small |Im z| there.
cld w_laplace_integral(cld z) {
    const RuleLD& g = rule20();
    const long double y = z.imag();
    const long double t_max = std::max(0.0L, -2 * y) + 14;  // e^{-49} beyond
    const long double freq = std::fabs(z.real()) + std::fabs(y) + 1;
    const int panels = static_cast<int>(t_max * freq / 2) + 20;
    const long double h = t_max / panels;
    cld s = 0;
    const cld i(0, 1);
    for (int p = 0; p < panels; ++p) {
        const long double c = (p + 0.5L) * h;
        for (std::size_t j = 0; j < g.x.size(); ++j) {
            const long double t = c + 0.5L * h * g.x[j];
            s += g.w[j] * 0.5L * h * std::exp(-t * t / 4 + i * z * t);
        }
    }
    return s / std::sqrt(kPiL);
}

// Asymptotic series w(z) ~ i/(sqrt(pi) z) sum_n (2n-1)!! / (2 z^2)^n, for
// Im z >= 0 and |z| >= 50: the smallest term is ~e^{-|z|^2}.
cld w_asymptotic(cld z) {
    const cld q = 1.0L / (2.0L * z * z);
    cld s = 0, term = 1;
    for (int n = 0; n < 200 && std::abs(term) > 1e-25L; ++n) {
        s += term;
        term *= static_cast<long double>(2 * n + 1) * q;
    }
    return cld(0, 1) / (std::sqrt(kPiL) * z) * s;
}

// Dawson's integral F(x) = int_0^x e^{t^2 - x^2} dt = int_0^x e^{-s (2x - s)} ds
// (s = x - t), x >= 0; the integrand is below e^{-s x}, so s beyond 46/x is dropped.
long double dawson_quadrature(long double x) {
    const RuleLD& g = rule20();
    const long double s_max = std::min(x, 46.0L / x);
    const int panels = 400;
    const long double h = s_max / panels;
    long double s = 0;
    for (int p = 0; p < panels; ++p) {
        for (std::size_t j = 0; j < g.x.size(); ++j) {
            const long double u = (p + 0.5L) * h + 0.5L * h * g.x[j];
            s += g.w[j] * 0.5L * h * std::exp(-u * (2 * x - u));
        }
    }
    return s;
}

double rel_err(cd value, cld ref) {
    const cd r(static_cast<double>(ref.real()), static_cast<double>(ref.imag()));
    return std::abs(value - r) / std::abs(r);
}

// ------------------------------------------------ scenes

struct Beam {
    glm::dvec3 p, d, t, b;
    double lambda = 500e-9;
    double sigma = 25 * 500e-9;
    double k = 2 * kPi / 500e-9;
    glm::dvec3 at(double x, double y, double z) const { return p + x * t + y * b + z * d; }
};

// A right-handed orthonormal frame around a direction not aligned with the
// world axes, so that projection bugs (swapped or transposed axes) show.
Beam make_beam(const glm::dvec3& p) {
    Beam beam;
    beam.p = p;
    beam.d = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    beam.t = glm::normalize(glm::cross(glm::dvec3(0.1, 0.9, 0.2), beam.d));
    beam.b = glm::cross(beam.d, beam.t);  // t x b = d
    return beam;
}

// The beam along the world z axis through the origin: plate vertices are
// then exact sums of the given coordinates, no rounding of the geometry.
Beam aligned_beam() {
    Beam beam;
    beam.p = glm::dvec3(0.0);
    beam.d = glm::dvec3(0, 0, 1);
    beam.t = glm::dvec3(1, 0, 0);
    beam.b = glm::dvec3(0, 1, 0);
    return beam;
}

ReferenceTriangle facing(ReferenceTriangle tri, const glm::dvec3& d, bool front) {
    const glm::dvec3 n = glm::cross(tri.v[1] - tri.v[0], tri.v[2] - tri.v[0]);
    if ((glm::dot(n, d) < 0) != front) {
        std::swap(tri.v[1], tri.v[2]);
    }
    return tri;
}

// The flat plate [x0, x1] x [y0, y1] at depth z0 of the beam frame, front facing.
std::vector<ReferenceTriangle> flat_plate(const Beam& beam, double x0, double x1, double y0,
                                          double y1, double z0) {
    const glm::dvec3 a = beam.at(x0, y0, z0), b = beam.at(x1, y0, z0);
    const glm::dvec3 c = beam.at(x1, y1, z0), e = beam.at(x0, y1, z0);
    return {facing({{a, b, c}}, beam.d, true), facing({{a, c, e}}, beam.d, true)};
}

// The same plate as an irregular fan around an interior point, with
// vertices on the edges too: triangles of many shapes and orientations.
std::vector<ReferenceTriangle> flat_plate_fan(const Beam& beam, double x0, double x1, double y0,
                                              double y1, double z0) {
    const double xm = x0 + 0.37 * (x1 - x0), ym = y0 + 0.58 * (y1 - y0);
    const glm::dvec3 centre = beam.at(x0 + 0.61 * (x1 - x0), y0 + 0.29 * (y1 - y0), z0);
    const std::vector<glm::dvec3> ring = {
        beam.at(x0, y0, z0), beam.at(xm, y0, z0), beam.at(x1, y0, z0), beam.at(x1, ym, z0),
        beam.at(x1, y1, z0), beam.at(x0, y1, z0), beam.at(x0, ym, z0)};
    std::vector<ReferenceTriangle> tris;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        tris.push_back(facing({{centre, ring[i], ring[(i + 1) % ring.size()]}}, beam.d, true));
    }
    return tris;
}

// Power of the rectangle [x0, x1] x [y0, y1]: separable erf product (std::erf).
double rectangle_power(double x0, double x1, double y0, double y1, double sigma) {
    const double s = sigma * std::sqrt(2.0);
    return 0.25 * (std::erf(x1 / s) - std::erf(x0 / s)) * (std::erf(y1 / s) - std::erf(y0 / s));
}

std::vector<glm::dvec2> disk_grid(double radius, int n) {
    std::vector<glm::dvec2> pts;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const glm::dvec2 xi(radius * (2.0 * i / (n - 1) - 1), radius * (2.0 * j / (n - 1) - 1));
            if (glm::length(xi) <= radius * (1 + 1e-12)) {
                pts.push_back(xi);
            }
        }
    }
    return pts;
}

}  // namespace

// ======================================================== Faddeeva function

TEST_CASE("Faddeeva w at the origin and on the imaginary axis", "[reference]") {
    const cd w0 = faddeeva_w(0.0);
    CHECK(std::abs(w0 - 1.0) < 1e-15);
    // w(iy) = e^{y^2} erfc(y) for real y (long double: e^{1e4} and erfc(100)
    // ~ 1e-4345 are representable there).
    for (long double y :
         {-20.0L, -5.0L, -1.0L, -0.1L, 1e-8L, 0.1L, 0.5L, 1.0L, 2.0L, 5.0L, 10.0L, 26.0L, 100.0L}) {
        const long double ref = std::exp(y * y) * std::erfc(y);
        const cd w = faddeeva_w(cd(0.0, static_cast<double>(y)));
        INFO("y = " << static_cast<double>(y));
        CHECK(rel_err(w, cld(ref, 0)) < 1e-14);
        CHECK(std::fabs(w.imag()) <= 1e-15 * std::abs(w));
    }
    // y = 1e3: the asymptotic series 1/(sqrt(pi) y) (1 - 1/(2y^2) + 3/(4y^4) - ...).
    const cd w_big = faddeeva_w(cd(0.0, 1e3));
    CHECK(rel_err(w_big, w_asymptotic(cld(0, 1e3L))) < 1e-14);
}

TEST_CASE("Faddeeva w on the real axis against Dawson's integral", "[reference]") {
    // w(x) = e^{-x^2} + 2i/sqrt(pi) F(x), F Dawson's integral (odd).
    // Tabulated (Abramowitz and Stegun 7.1, DLMF 7.2): F(1), F(2).
    CHECK(std::fabs(static_cast<double>(dawson_quadrature(1.0L)) - 0.5380795069127684) < 1e-15);
    CHECK(std::fabs(static_cast<double>(dawson_quadrature(2.0L)) - 0.3013403889237920) < 1e-15);
    for (long double x : {1e-6L, 0.01L, 0.3L, 0.92413887300459L, 1.0L, 1.7L, 2.5L, 3.9L, 6.0L, 9.5L,
                          15.0L, 30.0L}) {
        for (long double sign : {-1.0L, 1.0L}) {
            const long double xs = sign * x;
            const cld ref(std::exp(-x * x), sign * 2 / std::sqrt(kPiL) * dawson_quadrature(x));
            INFO("x = " << static_cast<double>(xs));
            CHECK(rel_err(faddeeva_w(cd(static_cast<double>(xs), 0.0)), ref) < 1e-14);
        }
    }
    // x = +-1e3: F ~ 1/(2x) sum (2n-1)!!/(2x^2)^n and e^{-x^2} = 0.
    for (double x : {-1e3, 1e3}) {
        CHECK(rel_err(faddeeva_w(cd(x, 0.0)), w_asymptotic(cld(x, 0))) < 1e-14);
    }
}

TEST_CASE("Faddeeva w in all four quadrants against the Laplace integral", "[reference]") {
    int checked = 0;
    for (double r : {0.05, 0.5, 1.3, 2.2, 3.0, 4.5, 7.0, 12.0, 20.0}) {
        for (int j = 0; j < 24; ++j) {
            const double theta = 2 * kPi * (j + 0.3) / 24;  // no point exactly on an axis
            const cd z = std::polar(r, theta);
            cld ref;
            if (z.imag() >= 0 || r <= 3.0) {
                ref = w_laplace_integral(cld(z.real(), z.imag()));
            } else {
                // Lower half plane, |z| > 3: the integral cancels badly there;
                // use w(z) = 2 e^{-z^2} - w(-z) evaluated in long double.
                const cld zl(z.real(), z.imag());
                ref = 2.0L * std::exp(-zl * zl) - w_laplace_integral(-zl);
            }
            INFO("z = " << z.real() << " + " << z.imag() << "i");
            // In the lower half plane w ~ 2 e^{-z^2} has relative condition
            // number 2|z|^2: allow eps times that.
            const double tol = z.imag() >= 0 ? 1e-14 : 1e-14 + 4e-16 * 2 * r * r;
            CHECK(rel_err(faddeeva_w(z), ref) < tol);
            ++checked;
        }
    }
    CHECK(checked == 9 * 24);
}

TEST_CASE("Faddeeva w at large arguments in all quadrants without overflow", "[reference]") {
    // Upper half plane: asymptotic series.
    for (cd z : {cd(1e3, 1.0), cd(-1e3, 1.0), cd(600.0, 800.0), cd(-800.0, 600.0), cd(3.0, 1e3),
                 cd(1e5, 1e-3), cd(-2e150, 3e150)}) {
        const cd w = faddeeva_w(z);
        INFO("z = " << z.real() << " + " << z.imag() << "i");
        REQUIRE(std::isfinite(w.real()));
        REQUIRE(std::isfinite(w.imag()));
        CHECK(rel_err(w, w_asymptotic(cld(z.real(), z.imag()))) < 1e-14);
    }
    // Lower half plane: w(z) = 2 e^{-z^2} - w(-z); integer parts make 2xy exact.
    for (cd z : {cd(1e3, -1.0), cd(-1e3, -1.0), cd(1e3, -999.0), cd(700.0, -700.0),
                 cd(-700.0, -700.0), cd(30.0, -31.0), cd(-30.0, -31.0)}) {
        const cld zl(z.real(), z.imag());
        const cld ref = 2.0L * std::exp(-zl * zl) - w_asymptotic(-zl);
        const cd w = faddeeva_w(z);
        INFO("z = " << z.real() << " + " << z.imag() << "i");
        REQUIRE(std::isfinite(w.real()));
        REQUIRE(std::isfinite(w.imag()));
        CHECK(rel_err(w, ref) < 1e-13);
    }
    // Where |w| exceeds the double range (w(-iy) = 2 e^{y^2} - w(iy)), the
    // result is +inf, never NaN.
    const cd w_inf = faddeeva_w(cd(0.0, -1e3));
    CHECK(std::isinf(w_inf.real()));
    CHECK(w_inf.real() > 0);
    CHECK(w_inf.imag() == 0.0);
    const cd w_inf2 = faddeeva_w(cd(10.0, -1e3));
    CHECK(std::isinf(std::abs(w_inf2)));
    CHECK(!std::isnan(w_inf2.real()));
    CHECK(!std::isnan(w_inf2.imag()));
}

TEST_CASE("Faddeeva w satisfies its differential equation across the real axis", "[reference]") {
    // w'(z) = -2 z w(z) + 2i/sqrt(pi); central differences on both sides of
    // the real axis, where the implementation switches to the reflection.
    const cd two_i_over_sqrt_pi(0.0, 2.0 / std::sqrt(kPi));
    for (double x : {-7.0, -2.0, -0.4, 0.0, 0.8, 3.0, 9.0}) {
        for (double y : {-0.5, -1e-3, 0.0, 1e-3, 0.5}) {
            const cd z(x, y);
            const double h = 1e-4;
            const cd dw = (faddeeva_w(z + h) - faddeeva_w(z - h)) / (2 * h);
            const cd dw_i = (faddeeva_w(z + cd(0, h)) - faddeeva_w(z - cd(0, h))) / cd(0, 2 * h);
            const cd expected = -2.0 * z * faddeeva_w(z) + two_i_over_sqrt_pi;
            INFO("z = " << x << " + " << y << "i");
            // Truncation h^2 |w'''| / 6 ~ 1e-8 (|w'''| < 100 here), rounding eps / h ~ 1e-12.
            CHECK(std::abs(dw - expected) < 1e-7 * (1 + std::abs(expected)));
            CHECK(std::abs(dw_i - expected) < 1e-7 * (1 + std::abs(expected)));
        }
    }
}

// ======================================================== psi by quadrature

TEST_CASE("Reference psi by quadrature matches the closed form for an offset rectangle",
          "[reference]") {
    // In a rotated frame (projection bugs show) and in the world frame,
    // where the plate's vertices carry no rounding. In the rotated frame
    // they do: ~eps |v - p| = 5e-21 m, a phase of ~6e-14 rad, so there the
    // plate differs from the closed form's by that much.
    for (int frame = 0; frame < 2; ++frame) {
        const Beam beam = frame == 0 ? make_beam(glm::dvec3(0.0)) : aligned_beam();
        const double s = beam.sigma;
        // 1.4 sigma x 1.3 sigma, offset from the beam centre, at a depth.
        const double x0 = 0.3 * s, x1 = 1.7 * s, y0 = -0.2 * s, y1 = 1.1 * s, z0 = 0.37 * s;
        const double max_psi = std::abs(psi_rectangle(x0, x1, y0, y1, z0, beam.k, s, {0.0, 0.0}));
        REQUIRE(max_psi > 0);
        const std::vector<glm::dvec2> grid = disk_grid(0.3, 21);
        for (int variant = 0; variant < 2; ++variant) {
            const auto tris = variant == 0 ? flat_plate(beam, x0, x1, y0, y1, z0)
                                           : flat_plate_fan(beam, x0, x1, y0, y1, z0);
            const ReferenceAperture ap =
                make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
            REQUIRE(ap.triangles.size() == tris.size());
            double max_err = 0, max_est = 0, min_margin = 1e300;
            for (const glm::dvec2& xi : grid) {
                const cd ref = psi_rectangle(x0, x1, y0, y1, z0, beam.k, s, xi);
                const auto e = psi_with_error(ap, xi);
                const double err = std::abs(e.value - ref);
                max_est = std::max(max_est, e.error_estimate);
                // The closed form's own error is ~1e-15 of max|psi|.
                min_margin = std::min(min_margin, e.error_estimate + 1e-14 * max_psi - err);
                max_err = std::max(max_err, err);
            }
            INFO("frame " << frame << ", triangulation " << variant
                          << ": max error / max|psi| = " << max_err / max_psi
                          << ", max estimate / max|psi| = " << max_est / max_psi);
            CHECK(max_err < 1e-6 * max_psi);
            // What is actually achieved (measured 3e-15 exact, 1.4e-14
            // rotated); far above that, the quadrature or the closed form broke.
            CHECK(max_err < 1e-12 * max_psi);
            CHECK(max_est < 1e-12 * max_psi);
            if (frame == 1) {
                // With exact inputs the estimate bounds the actual error.
                CHECK(min_margin >= 0);
            }
        }
    }
}

TEST_CASE("Reference psi converges at phases of 600 rad across a triangle", "[reference]") {
    const Beam beam = aligned_beam();  // exact vertices: errors are the quadrature's
    const double s = beam.sigma;
    // A 4 sigma = 100 lambda square centred on the beam: k |xi| times the
    // side is 2 pi 100 |xi|, ~600 rad at |xi| = 0.95 (~850 rad along the diagonal).
    const double h = 2 * s;
    const ReferenceAperture ap = make_reference_aperture(
        flat_plate(beam, -h, h, -h, h, 0.0), beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    const double max_psi = std::abs(psi_rectangle(-h, h, -h, h, 0.0, beam.k, s, {0.0, 0.0}));
    for (double r : {0.6, 0.95}) {
        for (double angle : {0.2, 1.1, 2.6}) {
            const glm::dvec2 xi(r * std::cos(angle), r * std::sin(angle));
            const cd ref = psi_rectangle(-h, h, -h, h, 0.0, beam.k, s, xi);
            const auto e = psi_with_error(ap, xi);
            const double err = std::abs(e.value - ref);
            INFO("xi = (" << xi.x << ", " << xi.y << "), |psi| = " << std::abs(ref)
                          << ", error = " << err << ", estimate = " << e.error_estimate);
            CHECK(err < 1e-6 * max_psi);
            // Also relative to the (much smaller) local value.
            CHECK(err < 1e-9 * std::abs(ref));
            CHECK(err <= e.error_estimate + 1e-14 * max_psi);
        }
    }
}

TEST_CASE("Reference psi error estimate bounds the actual error", "[reference]") {
    // With deliberately poor rules (10 and 6 points on pieces 40 rad across)
    // the errors are large. The estimate |fine - coarse| is then the error
    // of the coarse rule (the fine one being much better), so it bounds the
    // error of the fine result, pessimistically.
    const Beam beam = make_beam(glm::dvec3(0.0));
    const double s = beam.sigma;
    const double x0 = 0.3 * s, x1 = 1.7 * s, y0 = -0.2 * s, y1 = 1.1 * s;
    const ReferenceAperture ap = make_reference_aperture(
        flat_plate(beam, x0, x1, y0, y1, 0.0), beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    QuadratureOptions crude;
    crude.order = 10;
    crude.coarse_order = 6;
    crude.max_phase_rad = 40;
    QuadratureOptions coarse_only = crude;
    coarse_only.order = crude.coarse_order;
    coarse_only.coarse_order = 1;
    const double max_psi = std::abs(psi_rectangle(x0, x1, y0, y1, 0.0, beam.k, s, {0.0, 0.0}));
    double max_err = 0;
    for (const glm::dvec2 xi : {glm::dvec2(0.05, 0.0), glm::dvec2(0.2, -0.1), glm::dvec2(0.0, 0.3),
                                glm::dvec2(-0.25, 0.15)}) {
        const cd ref = psi_rectangle(x0, x1, y0, y1, 0.0, beam.k, s, xi);
        const auto e = psi_with_error(ap, xi, crude);
        const double err = std::abs(e.value - ref);
        const double err_coarse = std::abs(psi(ap, xi, coarse_only) - ref);
        INFO("xi = (" << xi.x << ", " << xi.y << "), error = " << err << ", estimate = "
                      << e.error_estimate << ", error of the coarse rule = " << err_coarse);
        CHECK(err <= e.error_estimate);
        CHECK(std::fabs(e.error_estimate - err_coarse) <= 0.1 * err_coarse);
        max_err = std::max(max_err, err);
    }
    CHECK(max_err > 1e-6 * max_psi);  // the crude rule really is poor
}

TEST_CASE("Reference psi of a half plane stays within the clipping bound", "[reference]") {
    // Triangles 100 sigma across: the quadrature drops pieces beyond
    // R = 12 sigma, the closed form does not. The difference must stay within
    // the estimate, which includes the bound exp(-R^2 / (4 sigma^2)) psi_plane(0);
    // with R = 8 sigma that bound (exp(-16) = 1.1e-7) dominates and must hold too.
    // The frame is the world's here: vertices 50 sigma = 1250 lambda away in
    // a rotated frame carry rounding of ~eps |v| = 7e-20 m, a phase of
    // ~1e-12 rad, which is a different plate than the closed form's.
    const Beam beam = aligned_beam();
    const double s = beam.sigma, k = beam.k;
    const double big = 50 * s;
    const ReferenceAperture ap =
        make_reference_aperture(flat_plate(beam, 0.0, big, -big, big, 0.1 * s), beam.p, beam.d,
                                beam.t, beam.b, beam.lambda, s);
    const double psi_plane0 = k / (2 * kPi) * 2 * std::sqrt(2 * kPi) * s;
    CHECK(std::abs(psi_rectangle(-big, big, -big, big, 0.0, k, s, {0.0, 0.0}) - psi_plane0) <
          1e-14 * psi_plane0);
    QuadratureOptions small_clip;
    small_clip.clip_radius_sigmas = 8;
    for (const glm::dvec2 xi :
         {glm::dvec2(0.0, 0.0), glm::dvec2(0.02, -0.01), glm::dvec2(0.2, 0.1)}) {
        const cd ref = psi_rectangle(0.0, big, -big, big, 0.1 * s, k, s, xi);
        const auto e = psi_with_error(ap, xi);
        const auto e8 = psi_with_error(ap, xi, small_clip);
        INFO("xi = (" << xi.x << ", " << xi.y << "), error = " << std::abs(e.value - ref)
                      << ", estimate = " << e.error_estimate << ", clipped at 8 sigma: error = "
                      << std::abs(e8.value - ref) << ", estimate = " << e8.error_estimate);
        CHECK(std::abs(e.value - ref) <= e.error_estimate);
        CHECK(e.error_estimate <= 1e-14 * psi_plane0);
        CHECK(std::abs(e8.value - ref) <= e8.error_estimate);
        CHECK(e8.error_estimate <= 1.01 * std::exp(-16.0) * psi_plane0);
    }
}

// ======================================================== normalisation

TEST_CASE("Plancherel: the far-field energy of a rectangle equals the intercepted power",
          "[reference]") {
    const Beam beam = make_beam(glm::dvec3(0.0));
    const double s = beam.sigma, k = beam.k;
    struct Case {
        double x0, x1, y0, y1;
        double xi_max;  // half-width of the integrated xi square
        double panel;   // Gauss-Legendre panel width in xi
    };
    // The offset rectangle (edges in the bright part of the beam: a slowly
    // decaying edge-diffraction tail) and a plate covering most of the beam.
    const Case cases[] = {{0.3 * s, 1.7 * s, -0.2 * s, 1.1 * s, 1.0, 0.025},
                          {-3.5 * s, 4.5 * s, -4.0 * s, 3.8 * s, 0.1, 0.0025}};
    const RuleLD g8 = gauss_legendre_ld(8);  // per panel
    for (const Case& c : cases) {
        const ReferenceAperture ap =
            make_reference_aperture(flat_plate(beam, c.x0, c.x1, c.y0, c.y1, 0.2 * s), beam.p,
                                    beam.d, beam.t, beam.b, beam.lambda, s);
        const double P_A = fsdiff::test::power(ap);
        REQUIRE(std::fabs(P_A - rectangle_power(c.x0, c.x1, c.y0, c.y1, s)) < 1e-14);

        // 1D nodes on [-xi_max, xi_max].
        std::vector<double> nodes, weights;
        const int panels = static_cast<int>(std::lround(2 * c.xi_max / c.panel));
        const double hp = 2 * c.xi_max / panels;
        for (int p = 0; p < panels; ++p) {
            for (std::size_t j = 0; j < g8.x.size(); ++j) {
                nodes.push_back(-c.xi_max + (p + 0.5) * hp +
                                0.5 * hp * static_cast<double>(g8.x[j]));
                weights.push_back(0.5 * hp * static_cast<double>(g8.w[j]));
            }
        }
        // Every node evaluated in 2D (no use of the separability of psi_rectangle).
        double energy = 0;
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            double row = 0;
            for (std::size_t j = 0; j < nodes.size(); ++j) {
                row += weights[j] * std::norm(psi_rectangle(c.x0, c.x1, c.y0, c.y1, 0.2 * s, k, s,
                                                            {nodes[i], nodes[j]}));
            }
            energy += weights[i] * row;
        }
        // Tail outside the square. The exact field of a rectangle is
        // separable, |psi|^2 = C^2 |I_x|^2 |I_y|^2, so the total is
        // energy * (1 + r_x)(1 + r_y) with r = (1D tail) / (1D integral over
        // |xi| < xi_max). Integrating I by parts, for large kappa
        //   |I(kappa)|^2 = (a0^2 + a1^2 - 2 a0 a1 cos(kappa (x1 - x0))) / kappa^2 + O(kappa^-3),
        // a_i = exp(-x_i^2 / (4 sigma^2)), so the tail over |xi| > X is
        // (2 / k) (a0^2 + a1^2) / (k X) up to a relative O(1 / (k X (x1 - x0))),
        // and the 1D integral is (2 pi / k) int_{x0}^{x1} exp(-x^2 / (2 sigma^2)) dx
        // up to that tail (a second-order effect on the total).
        auto ratio = [&](double a, double b) {
            const double ea = std::exp(-a * a / (4 * s * s)), eb = std::exp(-b * b / (4 * s * s));
            const double m =
                s * std::sqrt(kPi / 2) *
                (std::erf(b / (s * std::sqrt(2.0))) - std::erf(a / (s * std::sqrt(2.0))));
            return (ea * ea + eb * eb) / (kPi * k * c.xi_max * m);
        };
        const double rx = ratio(c.x0, c.x1), ry = ratio(c.y0, c.y1);
        const double tail = energy * ((1 + rx) * (1 + ry) - 1);
        const double total = energy + tail;
        INFO("P_A = " << P_A << ", energy in the square = " << energy << ", tail estimate = "
                      << tail << ", relative mismatch = " << (total - P_A) / P_A
                      << " (without the tail: " << (energy - P_A) / P_A << ")");
        CHECK(std::fabs(total - P_A) < 1e-3 * P_A);
        // Tighter, from the size of what is neglected: the tail estimate's
        // error is ~1 / (k X (x1 - x0)) < 1 % of the tail, itself < 0.6 % of P_A.
        CHECK(std::fabs(total - P_A) < 1e-4 * P_A);
        // The truncated integral falls short by about the estimated tail
        // (the estimate's own error is ~1 / (k X (x1 - x0)) of it, < 3 %).
        CHECK(energy < P_A);
        // (1e-9: the error of the grid quadrature itself, 8 nodes per fringe.)
        CHECK(std::fabs((P_A - energy) - tail) < 0.05 * tail + 1e-9 * P_A);
    }
}

TEST_CASE("Reference power: full beam, half plane and rectangles", "[reference]") {
    const Beam beam = make_beam(glm::dvec3(0.0));
    const double s = beam.sigma;
    auto power_of = [&](double x0, double x1, double y0, double y1) {
        return fsdiff::test::power(make_reference_aperture(
            flat_plate(beam, x0, x1, y0, y1, 0.0), beam.p, beam.d, beam.t, beam.b, beam.lambda, s));
    };
    const double big = 50 * s;  // triangles 100 sigma wide: clipped at 12 sigma
    CHECK(std::fabs(power_of(-big, big, -big, big) - 1.0) < 1e-14);
    CHECK(std::fabs(power_of(0.0, big, -big, big) - 0.5) < 1e-14);
    // A strip partly beyond the clip radius, and the offset rectangle.
    CHECK(std::fabs(power_of(-big, big, 2 * s, big) - rectangle_power(-big, big, 2 * s, big, s)) <
          1e-14);
    CHECK(std::fabs(power_of(0.3 * s, 1.7 * s, -0.2 * s, 1.1 * s) -
                    rectangle_power(0.3 * s, 1.7 * s, -0.2 * s, 1.1 * s, s)) < 1e-15);
    // An aperture entirely beyond the clip radius (12 sigma) intercepts nothing.
    CHECK(power_of(13 * s, 14 * s, 0.0, s) == 0.0);
}

// ======================================================== depth phase

TEST_CASE("Tilted plate: the depth gradient shifts the pattern by c(xi) g", "[reference]") {
    // A plate rotated by theta = 60 degrees about t: its points are
    //   x - p = a t + c (cos(theta) b + sin(theta) d) + z_off d,
    // so q = (a, c cos(theta)) and z = z_off + c sin(theta) = z_off + g.q with
    // g = (0, tan(theta)). With the depth factor c(xi) = 1 - cos(theta_o),
    //   psi(xi) = (k/2pi) int_A' phi(q) e^{-ik(xi.q - c(xi) (g.q + z_off))} d^2q
    //           = e^{i k c(xi) z_off} psi_flat(xi - c(xi) g)
    // of the projected (foreshortened) rectangle A' = [a0, a1] x [c0 cos(theta),
    // c1 cos(theta)] at depth 0: forward it is the shadow of the projection.
    const Beam beam = make_beam(glm::dvec3(0.0));
    const double s = beam.sigma, k = beam.k;
    const double theta = kPi / 3;
    const double a0 = 0.3 * s, a1 = 1.7 * s, c0 = -0.4 * s, c1 = 2.2 * s, z_off = 0.37 * s;
    const glm::dvec3 tilted = std::cos(theta) * beam.b + std::sin(theta) * beam.d;
    auto at = [&](double a, double c) { return beam.p + a * beam.t + c * tilted + z_off * beam.d; };
    const std::vector<ReferenceTriangle> tris = {
        facing({{at(a0, c0), at(a1, c0), at(a1, c1)}}, beam.d, true),
        facing({{at(a0, c0), at(a1, c1), at(a0, c1)}}, beam.d, true)};
    const ReferenceAperture ap =
        make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    REQUIRE(ap.triangles.size() == 2);
    const glm::dvec2 g(0.0, std::tan(theta));
    for (const auto& tri : ap.triangles) {
        CHECK(glm::length(tri.grad_z - g) < 1e-12);
    }
    const double y0 = c0 * std::cos(theta), y1 = c1 * std::cos(theta);
    CHECK(std::fabs(ap.triangles[0].area_m2 + ap.triangles[1].area_m2 - (a1 - a0) * (y1 - y0)) <
          1e-12 * (a1 - a0) * (y1 - y0));

    auto flat = [&](const glm::dvec2& xi) { return psi_rectangle(a0, a1, y0, y1, 0.0, k, s, xi); };
    const double max_psi = std::abs(flat({0.0, 0.0}));
    double max_err = 0, min_unshifted_diff = 1e300;
    for (const glm::dvec2& xi : disk_grid(0.3, 5)) {
        const double c = fsdiff::test::depth_phase_factor(xi);
        const cd value = psi(ap, xi);
        const cd shifted = std::polar(1.0, k * c * z_off) * flat(xi - c * g);
        max_err = std::max(max_err, std::abs(value - shifted));
        // Away from xi = 0 the projection alone is wrong by far more (the test
        // is sensitive to the depth phase).
        if (glm::length(xi) > 0.1)
            min_unshifted_diff = std::min(min_unshifted_diff,
                                          std::abs(std::abs(value) - std::abs(flat(xi))) + 1e-300);
    }
    INFO("max error / max|psi| = " << max_err / max_psi
                                   << ", min unshifted diff = " << min_unshifted_diff / max_psi);
    CHECK(max_err < 1e-12 * max_psi);
    CHECK(min_unshifted_diff > 1e-6 * max_psi);
    // Forward, the tilted plate is its projection (c(0) = 0).
    CHECK(std::abs(psi(ap, {0.0, 0.0}) - flat({0.0, 0.0})) < 1e-12 * max_psi);
    CHECK(fsdiff::test::depth_phase_factor({0.6, 0.8}) == 1.0);
    CHECK(std::fabs(fsdiff::test::depth_phase_factor({1e-5, 0.0}) - (0.5e-10 + 0.125e-20)) <
          1e-14 * 0.5e-10);
}

// ======================================================== frames and inputs

TEST_CASE("Reference aperture is invariant under a large translation", "[reference]") {
    // Coordinates on a dyadic grid of 2^-36 m, so that adding 1e4 m (an
    // integer, below 2^14) is exact in double, and so is subtracting p back:
    // the translated scene is exactly the same geometry. Any deviation then
    // comes from the implementation mixing world coordinates into phases
    // (k ~ 1.3e7 /m, so an ulp of 1e4 m is 2e-5 rad).
    auto snap = [](const glm::dvec3& v) {
        const double grid = std::ldexp(1.0, -36);
        return glm::dvec3(std::round(v.x / grid) * grid, std::round(v.y / grid) * grid,
                          std::round(v.z / grid) * grid);
    };
    const Beam beam = make_beam(snap(glm::dvec3(1.25e-3, -2.5e-4, 7.5e-4)));
    const double s = beam.sigma;
    std::vector<ReferenceTriangle> tris =
        flat_plate(beam, 0.3 * s, 1.7 * s, -0.2 * s, 1.1 * s, 0.4 * s);
    tris.push_back(
        facing({{beam.at(-1.5 * s, -1.0 * s, 0.1 * s), beam.at(-0.2 * s, -1.4 * s, 0.9 * s),
                 beam.at(-0.6 * s, 0.3 * s, -0.5 * s)}},
               beam.d, true));
    for (auto& tri : tris) {
        for (auto& v : tri.v) {
            v = snap(v);
        }
    }
    const glm::dvec3 shift(1e4, -1e4, 1e4);
    std::vector<ReferenceTriangle> moved = tris;
    for (auto& tri : moved) {
        for (auto& v : tri.v) {
            v += shift;
        }
    }
    const ReferenceAperture ap =
        make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    const ReferenceAperture ap_moved =
        make_reference_aperture(moved, beam.p + shift, beam.d, beam.t, beam.b, beam.lambda, s);
    REQUIRE(ap.triangles.size() == 3);
    REQUIRE(ap_moved.triangles.size() == 3);
    const double P = fsdiff::test::power(ap);
    CHECK(std::fabs(fsdiff::test::power(ap_moved) - P) <= 1e-9 * P);
    for (const glm::dvec2 xi :
         {glm::dvec2(0.0, 0.0), glm::dvec2(0.1, -0.05), glm::dvec2(-0.3, 0.2)}) {
        const cd a = psi(ap, xi), b = psi(ap_moved, xi);
        INFO("xi = (" << xi.x << ", " << xi.y << ")");
        CHECK(std::abs(a - b) <= 1e-9 * std::abs(a));
    }
}

TEST_CASE("Back faces and edge-on faces are ignored", "[reference]") {
    const Beam beam = make_beam(glm::dvec3(0.0));
    const double s = beam.sigma, k = beam.k;
    const double x0 = 0.3 * s, x1 = 1.7 * s, y0 = -0.2 * s, y1 = 1.1 * s, z0 = 0.25 * s;
    const double z1 = z0 + 2 * s;
    // A box aligned with the beam frame, outward normals: the face at z0
    // faces the beam, the one at z1 faces away, the four sides are edge-on.
    auto corner = [&](int i) {
        return beam.at((i & 1) ? x1 : x0, (i & 2) ? y1 : y0, (i & 4) ? z1 : z0);
    };
    const glm::dvec3 centre = beam.at(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    auto outward = [&](ReferenceTriangle tri) {
        const glm::dvec3 n = glm::cross(tri.v[1] - tri.v[0], tri.v[2] - tri.v[0]);
        if (glm::dot(n, tri.v[0] - centre) < 0) {
            std::swap(tri.v[1], tri.v[2]);
        }
        return tri;
    };
    std::vector<ReferenceTriangle> box;
    for (const auto& f : faces) {
        box.push_back(outward({{corner(f[0]), corner(f[1]), corner(f[2])}}));
        box.push_back(outward({{corner(f[0]), corner(f[2]), corner(f[3])}}));
    }
    const ReferenceAperture ap =
        make_reference_aperture(box, beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    CHECK(ap.triangles.size() == 2);
    CHECK(ap.back_faces == 2);
    CHECK(ap.degenerate == 8);  // |n.d| of the sides is rounding, ~1e-16 |n|
    const double max_psi = std::abs(psi_rectangle(x0, x1, y0, y1, z0, k, s, {0.0, 0.0}));
    for (const glm::dvec2 xi : {glm::dvec2(0.0, 0.0), glm::dvec2(0.12, -0.2)}) {
        CHECK(std::abs(psi(ap, xi) - psi_rectangle(x0, x1, y0, y1, z0, k, s, xi)) <
              1e-12 * max_psi);
    }

    // The same box seen obliquely has three front faces; psi equals that of
    // the front faces alone (selected here by the test's own n.d < 0).
    Beam oblique = beam;
    oblique.d = glm::normalize(beam.d + 0.4 * beam.t + 0.3 * beam.b);
    oblique.t = glm::normalize(glm::cross(beam.b, oblique.d));
    oblique.b = glm::cross(oblique.d, oblique.t);
    std::vector<ReferenceTriangle> front;
    for (const auto& tri : box) {
        if (glm::dot(glm::cross(tri.v[1] - tri.v[0], tri.v[2] - tri.v[0]), oblique.d) < 0) {
            front.push_back(tri);
        }
    }
    REQUIRE(front.size() == 6);
    const ReferenceAperture ap_box =
        make_reference_aperture(box, oblique.p, oblique.d, oblique.t, oblique.b, oblique.lambda, s);
    const ReferenceAperture ap_front = make_reference_aperture(
        front, oblique.p, oblique.d, oblique.t, oblique.b, oblique.lambda, s);
    CHECK(ap_box.triangles.size() == 6);
    CHECK(ap_box.back_faces == 6);
    const glm::dvec2 xi(0.07, 0.03);
    const cd a = psi(ap_box, xi), b = psi(ap_front, xi);
    CHECK(std::abs(a - b) <= 1e-15 * std::abs(a));
    CHECK(std::abs(a) > 0);

    // A plate wound the other way is all back faces: nothing is intercepted.
    std::vector<ReferenceTriangle> reversed = flat_plate(beam, x0, x1, y0, y1, z0);
    for (auto& tri : reversed) {
        std::swap(tri.v[1], tri.v[2]);
    }
    const ReferenceAperture ap_rev =
        make_reference_aperture(reversed, beam.p, beam.d, beam.t, beam.b, beam.lambda, s);
    CHECK(ap_rev.triangles.empty());
    CHECK(ap_rev.back_faces == 2);
    CHECK(fsdiff::test::power(ap_rev) == 0.0);
    CHECK(psi(ap_rev, {0.01, 0.0}) == cd(0.0, 0.0));
}

TEST_CASE("make_reference_aperture rejects bad frames and beams", "[reference]") {
    const Beam beam = make_beam(glm::dvec3(0.0));
    const auto tris = flat_plate(beam, 0.0, beam.sigma, 0.0, beam.sigma, 0.0);
    CHECK_THROWS_AS(make_reference_aperture(tris, beam.p, 2.0 * beam.d, beam.t, beam.b, beam.lambda,
                                            beam.sigma),
                    std::invalid_argument);
    CHECK_THROWS_AS(
        make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.d, beam.lambda, beam.sigma),
        std::invalid_argument);
    CHECK_THROWS_AS(make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.b, -1.0, beam.sigma),
                    std::invalid_argument);
    CHECK_THROWS_AS(make_reference_aperture(tris, beam.p, beam.d, beam.t, beam.b, beam.lambda,
                                            std::numeric_limits<double>::quiet_NaN()),
                    std::invalid_argument);
    CHECK_THROWS_AS(psi_rectangle(0, 1, 0, 1, 0, 1.0, 0.0, {0, 0}), std::invalid_argument);
}
