// Independent reference for the exact Fraunhofer integral; see the header
// for the conventions and contracts.
#include "tests/support/fraunhofer_reference.h"

#include "tests/support/gauss_legendre.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace fsdiff::test {
namespace {

using cdouble = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxOrder = 64;  // gauss_rule's highest order

}  // namespace

double depth_phase_factor(const glm::dvec2& xi) {
    // 1 - sqrt(1 - r^2) = r^2 / (1 + sqrt(1 - r^2)): no cancellation at small r.
    const double r2 = glm::dot(xi, xi);
    return r2 / (1.0 + std::sqrt(std::max(0.0, 1.0 - r2)));
}

namespace {

// Neumaier's compensated summation. Quadratures here add up to ~1e7 terms
// of one sign; plain summation then drifts by ~1e-12 (measured on the power
// of a plane), compensated summation stays at a few eps.
class Sum {
  public:
    void add(double v) {
        const double t = sum_ + v;
        comp_ += std::fabs(sum_) >= std::fabs(v) ? (sum_ - t) + v : (v - t) + sum_;
        sum_ = t;
    }
    double value() const { return sum_ + comp_; }

  private:
    double sum_ = 0.0;
    double comp_ = 0.0;
};

class ComplexSum {
  public:
    void add(cdouble v) {
        re_.add(v.real());
        im_.add(v.imag());
    }
    cdouble value() const { return {re_.value(), im_.value()}; }

  private:
    Sum re_, im_;
};

// ------------------------------------------------------------ geometry

double cross2(const glm::dvec2& a, const glm::dvec2& b) {
    return a.x * b.y - a.y * b.x;
}

// Distance from the origin to the segment [a, b].
double origin_segment_distance(const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 e = b - a;
    const double ee = glm::dot(e, e);
    double s = ee > 0.0 ? -glm::dot(a, e) / ee : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    return glm::length(a + s * e);
}

// Distance from the origin to the (closed) triangle abc of either winding.
double origin_triangle_distance(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    const double s0 = cross2(b - a, -a);
    const double s1 = cross2(c - b, -b);
    const double s2 = cross2(a - c, -c);
    const bool inside =
        (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0);
    if (inside) {
        return 0.0;
    }
    return std::min({origin_segment_distance(a, b), origin_segment_distance(b, c),
                     origin_segment_distance(c, a)});
}

double diameter(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
}

struct Piece {
    glm::dvec2 a, b, c;
};

// Calls f(q, weight) for the nodes of the order x order Gauss-Legendre rule
// on the Duffy-collapsed square of the piece:
// q(u, v) = a + u (b - a) + u v (c - b), d^2q = 2 |S| u du dv.
template <typename F>
void for_each_node(const Piece& pc, const GaussRule& rule, F&& f) {
    const glm::dvec2 ba = pc.b - pc.a;
    const glm::dvec2 cb = pc.c - pc.b;
    const double jac = std::fabs(cross2(ba, cb));  // 2 |S|
    for (std::size_t i = 0; i < rule.x.size(); ++i) {
        const double u = rule.x[i];
        const double wu = rule.w[i] * u * jac;
        for (std::size_t j = 0; j < rule.x.size(); ++j) {
            f(pc.a + u * (ba + rule.x[j] * cb), wu * rule.w[j]);
        }
    }
}

// Calls integrate(piece) for the pieces of triangle abc. Coarse stage:
// split into four similar triangles (edge midpoints) while the diameter
// exceeds split_size, dropping pieces wholly beyond clip_radius (this keeps
// triangles much larger than the beam cheap). Fine stage: cut each remaining
// piece uniformly into m^2 similar triangles, m = ceil(diameter / h_max), so
// the pieces are no smaller than needed. Sets clipped when a piece is dropped.
template <typename F>
void for_each_piece(const Piece& root, double split_size, double h_max, double clip_radius,
                    std::size_t max_pieces, std::size_t& pieces, bool& clipped, F&& integrate) {
    auto visit = [&](const Piece& pc) {
        if (origin_triangle_distance(pc.a, pc.b, pc.c) > clip_radius) {
            clipped = true;
            return;
        }
        if (++pieces > max_pieces) {
            throw std::runtime_error("fraunhofer_reference: more than " +
                                     std::to_string(max_pieces) +
                                     " quadrature pieces; raise QuadratureOptions::max_pieces");
        }
        integrate(pc);
    };
    std::vector<Piece> stack{root};
    while (!stack.empty()) {
        const Piece pc = stack.back();
        stack.pop_back();
        if (origin_triangle_distance(pc.a, pc.b, pc.c) > clip_radius) {
            clipped = true;
            continue;
        }
        const double diam = diameter(pc.a, pc.b, pc.c);
        if (diam > split_size) {
            const glm::dvec2 ab = 0.5 * (pc.a + pc.b);
            const glm::dvec2 bc = 0.5 * (pc.b + pc.c);
            const glm::dvec2 ca = 0.5 * (pc.c + pc.a);
            stack.push_back({pc.a, ab, ca});
            stack.push_back({ab, pc.b, bc});
            stack.push_back({ca, bc, pc.c});
            stack.push_back({bc, ca, ab});
            continue;
        }
        const double m_real = std::ceil(diam / h_max);
        if (!(m_real * m_real <= static_cast<double>(max_pieces))) {
            throw std::runtime_error("fraunhofer_reference: a triangle needs more than " +
                                     std::to_string(max_pieces) + " quadrature pieces");
        }
        const int m = std::max(1, static_cast<int>(m_real));
        if (m == 1) {
            visit(pc);
            continue;
        }
        const glm::dvec2 eb = (pc.b - pc.a) / static_cast<double>(m);
        const glm::dvec2 ec = (pc.c - pc.a) / static_cast<double>(m);
        auto node = [&](int i, int j) {
            return pc.a + static_cast<double>(i) * eb + static_cast<double>(j) * ec;
        };
        for (int i = 0; i < m; ++i) {
            for (int j = 0; i + j < m; ++j) {
                visit({node(i, j), node(i + 1, j), node(i, j + 1)});
                if (i + j + 2 <= m) {
                    visit({node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
                }
            }
        }
    }
}

void check_options(const QuadratureOptions& o) {
    if (o.order < 2 || o.order > kMaxOrder || o.coarse_order < 1 || o.coarse_order >= o.order ||
        !(o.max_phase_rad > 0.0) || !(o.max_piece_sigmas > 0.0) || !(o.clip_radius_sigmas > 0.0)) {
        throw std::invalid_argument("fraunhofer_reference: invalid QuadratureOptions");
    }
}

// ------------------------------------------------------------ Faddeeva

// Weideman (1994): with L = sqrt(N / sqrt(2)) and Z = (L + i z) / (L - i z),
//   w(z) ~= 2 sum_{n=1..N} a_n Z^(n-1) / (L - i z)^2 + 1 / (sqrt(pi) (L - i z)),
// Im z >= 0, where a_n are the Fourier coefficients of
// f(t) = exp(-t^2) (L^2 + t^2) in theta, t = L tan(theta / 2), computed by
// the trapezoidal rule on 2M = 4N points (spectrally accurate: f is smooth
// and periodic in theta).
constexpr int kWeidemanN = 40;

struct Weideman {
    double L = 0;
    std::array<double, kWeidemanN + 1> a{};  // a[1..N]
};

const Weideman& weideman() {
    static const Weideman coeffs = [] {
        Weideman W;
        const int M = 2 * kWeidemanN;
        W.L = std::sqrt(kWeidemanN / std::sqrt(2.0));
        for (int n = 1; n <= kWeidemanN; ++n) {
            double s = 0.0;
            for (int j = -M + 1; j <= M - 1; ++j) {
                const double theta = j * kPi / M;
                const double t = W.L * std::tan(0.5 * theta);
                s += std::exp(-t * t) * (W.L * W.L + t * t) * std::cos(n * theta);
            }
            W.a[static_cast<std::size_t>(n)] = s / (2.0 * M);
        }
        return W;
    }();
    return coeffs;
}

cdouble faddeeva_upper(cdouble z) {
    const Weideman& W = weideman();
    const cdouble iz(-z.imag(), z.real());
    const cdouble den = W.L - iz;
    const cdouble Z = (W.L + iz) / den;
    cdouble poly = 0.0;
    for (int n = kWeidemanN; n >= 1; --n) {
        poly = poly * Z + W.a[static_cast<std::size_t>(n)];
    }
    // For huge |z| den^2 overflows to inf and the first term correctly vanishes.
    return 2.0 * poly / (den * den) + (1.0 / std::sqrt(kPi)) / den;
}

// ------------------------------------------------------------ closed form

// J(x, kappa) = int_x^inf exp(-s^2 / (4 sigma^2) - i kappa s) ds, bounded for
// every argument: with u = x / (2 sigma), c = kappa sigma,
//   J = sigma sqrt(pi) exp(-c^2) erfc(u + i c)
//     = sigma sqrt(pi) exp(-u^2 - 2 i u c) w(-c + i u)            (u >= 0),
// and for u < 0, J(x, kappa) = 2 sigma sqrt(pi) exp(-c^2) - J(-x, -kappa).
// w is thus only called in the closed upper half plane.
cdouble tail_integral(double x, double kappa, double sigma) {
    const double c = kappa * sigma;
    const double sp = sigma * std::sqrt(kPi);
    if (x >= 0.0) {
        const double u = x / (2.0 * sigma);
        return sp * std::exp(-u * u) * std::polar(1.0, -2.0 * u * c) * faddeeva_upper({-c, u});
    }
    const double u = -x / (2.0 * sigma);
    const cdouble mirrored =
        sp * std::exp(-u * u) * std::polar(1.0, 2.0 * u * c) * faddeeva_upper({c, u});
    return 2.0 * sp * std::exp(-c * c) - mirrored;
}

cdouble interval_integral(double a, double c, double kappa, double sigma) {
    return tail_integral(a, kappa, sigma) - tail_integral(c, kappa, sigma);
}

void check_beam(double k, double sigma) {
    if (!(k > 0.0) || !std::isfinite(k) || !(sigma > 0.0) || !std::isfinite(sigma)) {
        throw std::invalid_argument(
            "fraunhofer_reference: k and sigma must be positive and finite");
    }
}

}  // namespace

// ------------------------------------------------------------ public API

double ProjectedTriangle::depth(const glm::dvec2& qq) const {
    return z[0] + glm::dot(grad_z, qq - q[0]);
}

ReferenceAperture make_reference_aperture(const std::vector<ReferenceTriangle>& triangles,
                                          const glm::dvec3& p, const glm::dvec3& d,
                                          const glm::dvec3& t, const glm::dvec3& b,
                                          double wavelength_m, double sigma_m) {
    const double tol = 1e-9;
    if (std::fabs(glm::dot(d, d) - 1.0) > tol || std::fabs(glm::dot(t, t) - 1.0) > tol ||
        std::fabs(glm::dot(b, b) - 1.0) > tol || std::fabs(glm::dot(t, b)) > tol ||
        std::fabs(glm::dot(t, d)) > tol || std::fabs(glm::dot(b, d)) > tol) {
        throw std::invalid_argument("make_reference_aperture: d, t, b must be orthonormal");
    }
    if (!(wavelength_m > 0.0) || !std::isfinite(wavelength_m)) {
        throw std::invalid_argument("make_reference_aperture: wavelength must be positive");
    }
    ReferenceAperture ap;
    ap.wavelength_m = wavelength_m;
    ap.k = 2.0 * kPi / wavelength_m;
    ap.sigma_m = sigma_m;
    check_beam(ap.k, sigma_m);

    for (const ReferenceTriangle& tri : triangles) {
        // Local to p first: world coordinates never meet a phase.
        const glm::dvec3 l0 = tri.v[0] - p;
        const glm::dvec3 l1 = tri.v[1] - p;
        const glm::dvec3 l2 = tri.v[2] - p;
        const glm::dvec3 n = glm::cross(l1 - l0, l2 - l0);
        const double n_len = glm::length(n);
        const double nd = glm::dot(n, d);
        if (!(n_len > 0.0) || !std::isfinite(n_len) || !std::isfinite(nd)) {
            ++ap.degenerate;
            continue;
        }
        if (std::fabs(nd) <= 1e-12 * n_len) {
            ++ap.degenerate;
            continue;
        }
        if (nd > 0.0) {
            ++ap.back_faces;
            continue;
        }
        ProjectedTriangle pt;
        const glm::dvec3 l[3] = {l0, l1, l2};
        for (int i = 0; i < 3; ++i) {
            pt.q[i] = {glm::dot(t, l[i]), glm::dot(b, l[i])};
            pt.z[i] = glm::dot(d, l[i]);
        }
        // Plane n.(x - l0) = 0 with x = q_t t + q_b b + z d:
        // z(q) = z0 - (n.t (q_t - q0_t) + n.b (q_b - q0_b)) / n.d.
        pt.grad_z = {-glm::dot(n, t) / nd, -glm::dot(n, b) / nd};
        pt.area_m2 = 0.5 * std::fabs(cross2(pt.q[1] - pt.q[0], pt.q[2] - pt.q[0]));
        ap.triangles.push_back(pt);
    }
    return ap;
}

PsiEstimate psi_with_error(const ReferenceAperture& ap, const glm::dvec2& xi,
                           const QuadratureOptions& options) {
    check_options(options);
    check_beam(ap.k, ap.sigma_m);
    const double k = ap.k;
    const double sigma = ap.sigma_m;
    const double inv4s2 = 1.0 / (4.0 * sigma * sigma);
    const double clip_radius = options.clip_radius_sigmas * sigma;
    const GaussRule& fine = gauss_rule(options.order);
    const GaussRule& coarse = gauss_rule(options.coarse_order);

    ComplexSum sum_fine;
    ComplexSum sum_coarse;
    Sum sum_abs;
    PsiEstimate result;
    bool clipped = false;

    for (const ProjectedTriangle& tri : ap.triangles) {
        // On this face k (xi.q - c z(q)) = K.q - k c z(0), with c = 1 - cos(theta_o),
        // K = k (xi - c grad_z) and z(0) the depth of the face's plane on the
        // beam axis, so the integrand is exp(-|q|^2 / (4 sigma^2) - i (K.q + phase0)).
        const double c = depth_phase_factor(xi);
        const glm::dvec2 K = k * (xi - c * tri.grad_z);
        const double phase0 = -k * c * tri.depth(glm::dvec2(0.0));
        const double K_len = glm::length(K);
        double h_max = options.max_piece_sigmas * sigma;
        if (K_len > 0.0) {
            h_max = std::min(h_max, options.max_phase_rad / K_len);
        }
        auto integrand = [&](const glm::dvec2& q, double weight) {
            const double amp = weight * std::exp(-glm::dot(q, q) * inv4s2);
            const double ph = -(glm::dot(K, q) + phase0);
            return std::make_pair(amp, amp * cdouble(std::cos(ph), std::sin(ph)));
        };
        for_each_piece({tri.q[0], tri.q[1], tri.q[2]}, options.max_piece_sigmas * sigma, h_max,
                       clip_radius, options.max_pieces, result.pieces, clipped,
                       [&](const Piece& pc) {
                           for_each_node(pc, fine, [&](const glm::dvec2& q, double weight) {
                               const auto [amp, value] = integrand(q, weight);
                               sum_fine.add(value);
                               sum_abs.add(amp);
                           });
                           for_each_node(pc, coarse, [&](const glm::dvec2& q, double weight) {
                               sum_coarse.add(integrand(q, weight).second);
                           });
                       });
    }
    const double scale = k / (2.0 * kPi) / std::sqrt(2.0 * kPi * sigma * sigma);
    result.value = scale * sum_fine.value();
    result.error_estimate =
        scale * (std::abs(sum_fine.value() - sum_coarse.value()) + 16.0 * kEps * sum_abs.value());
    if (clipped) {
        const double r2 = options.clip_radius_sigmas * options.clip_radius_sigmas;
        result.error_estimate +=
            k / (2.0 * kPi) * 2.0 * std::sqrt(2.0 * kPi) * sigma * std::exp(-r2 / 4.0);
    }
    return result;
}

std::complex<double> psi(const ReferenceAperture& ap, const glm::dvec2& xi,
                         const QuadratureOptions& options) {
    // The coarse pass costs (coarse_order / order)^2 extra; psi() skips it
    // by asking for the cheapest coarse rule.
    QuadratureOptions o = options;
    o.coarse_order = 1;
    return psi_with_error(ap, xi, o).value;
}

double power(const ReferenceAperture& ap, const QuadratureOptions& options) {
    check_options(options);
    check_beam(ap.k, ap.sigma_m);
    const double sigma = ap.sigma_m;
    const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
    const GaussRule& rule = gauss_rule(options.order);
    Sum sum;
    std::size_t pieces = 0;
    bool clipped = false;
    for (const ProjectedTriangle& tri : ap.triangles) {
        const double h = options.max_piece_sigmas * sigma;
        for_each_piece({tri.q[0], tri.q[1], tri.q[2]}, h, h, options.clip_radius_sigmas * sigma,
                       options.max_pieces, pieces, clipped, [&](const Piece& pc) {
                           for_each_node(pc, rule, [&](const glm::dvec2& q, double weight) {
                               sum.add(weight * std::exp(-glm::dot(q, q) * inv2s2));
                           });
                       });
    }
    return sum.value() / (2.0 * kPi * sigma * sigma);
}

std::complex<double> psi_rectangle(double x0, double x1, double y0, double y1, double z0, double k,
                                   double sigma, const glm::dvec2& xi) {
    check_beam(k, sigma);
    const cdouble ix = interval_integral(x0, x1, k * xi.x, sigma);
    const cdouble iy = interval_integral(y0, y1, k * xi.y, sigma);
    const double scale = k / (2.0 * kPi) / std::sqrt(2.0 * kPi * sigma * sigma);
    return scale * std::polar(1.0, k * depth_phase_factor(xi) * z0) * ix * iy;
}

std::complex<double> faddeeva_w(std::complex<double> z) {
    if (z.imag() >= 0.0) {
        return faddeeva_upper(z);
    }
    // w(z) = 2 exp(-z^2) - w(-z); -z^2 = (y^2 - x^2) - 2 i x y.
    const double x = z.real();
    const double y = z.imag();
    const double mod = 2.0 * std::exp((y - x) * (y + x));
    const double arg = -2.0 * x * y;
    const double s = std::sin(arg);
    const cdouble e(mod * std::cos(arg), s == 0.0 ? 0.0 : mod * s);
    return e - faddeeva_upper(-z);
}

}  // namespace fsdiff::test
