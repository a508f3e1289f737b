#include "diffraction/edge_wave.h"

#include <algorithm>
#include <cmath>

namespace fsdiff::diffraction {

namespace {

// sqrt((1 - exp(-s/6)) / s) for s = |zeta|^2 >= 0: the mask divided by
// |zeta|, finite at 0 (1/sqrt(6)).
double mask_over_radius(double s) {
    if (s < 1e-300)
        return 0.40824829046386301637;  // 1/sqrt(6)
    return std::sqrt(-std::expm1(-s / 6.0) / s);
}
}  // namespace

double sinc(double x) {
    // sin(x)/x = 1 - x^2/6 + x^4/120 - ...; below 1e-4 the series' next
    // term is below double rounding.
    if (std::abs(x) < 1e-4)
        return 1.0 - x * x / 6.0;
    return std::sin(x) / x;
}

double cos_minus_sinc_over_x(double x) {
    // cos y - sin(y)/y = sum_{n>=1} (-1)^n y^(2n) 2n / (2n+1)!,  y = x/2:
    // a series without cancellation for |y| < 1, where the closed form
    // loses up to 3 digits; beyond, the closed form is accurate.
    if (x == 0.0)
        return 0.0;  // the limit; keeps -0 and +0 alike
    const double y = 0.5 * x;
    if (std::abs(y) < 1.0) {
        const double y2 = y * y;
        double term = 1.0;  // (-1)^n y^(2n) / (2n+1)! built incrementally
        double sum = 0.0;
        for (int n = 1; n <= 12; ++n) {
            term *= -y2 / ((2.0 * n) * (2.0 * n + 1.0));
            sum += term * (2.0 * n);
        }
        return sum / x;
    }
    return (std::cos(y) - std::sin(y) / y) / x;
}

double alpha1(double zx, double zy) {
    const double r2 = zx * zx + zy * zy;
    return zy / (kTwoPiD * r2) * cos_minus_sinc_over_x(zx);
}

double alpha2(double zx, double zy) {
    const double r2 = zx * zx + zy * zy;
    return zy / (kTwoPiD * r2) * sinc(0.5 * zx);
}

double depth_phase_factor(glm::dvec2 xi) {
    const double r2 = glm::dot(xi, xi);
    return r2 / (1.0 + std::sqrt(std::max(0.0, 1.0 - r2)));
}

MaskedAlphas masked_alphas(double zx, double zy, double mask_scale) {
    return masked_alphas_sloped(zx, zy, mask_scale, std::hypot(zx, zy));
}

MaskedAlphas masked_alphas_sloped(double zx, double zy, double mask_scale, double direct_radius) {
    MaskedAlphas out;
    const double r = std::hypot(zx, zy);
    if (!(r > 0.0) || !std::isfinite(r))
        return out;  // zeta' = 0: no defined limit; 0
    // sqrt(1 - chi(s r)) / r = s * mask_over_radius((s r)^2): finite at r -> 0.
    // The other peak's mask is the larger chi only when its radius is the
    // smaller one, so its quotient by r stays finite too.
    const double s = mask_scale;
    const double rd = std::min(direct_radius, r);
    const double mask_over_r = rd < r ? std::sqrt(-std::expm1(-(s * rd) * (s * rd) / 6.0)) / r
                                      : s * mask_over_radius((s * r) * (s * r));
    const double common = (zy / r) * mask_over_r / kTwoPiD;  // zeta_y / (2 pi |zeta|^2) * mask
    out.alpha1 = common * cos_minus_sinc_over_x(zx);
    out.alpha2 = common * sinc(0.5 * zx);
    return out;
}

cdouble edge_wave(const EdgePiece& edge, glm::dvec2 xi, double k, bool remove_zeroth_order) {
    const double len = glm::length(edge.e);
    if (!(len > 0.0))
        return 0.0;
    const glm::dvec2 m(edge.e.y / len, -edge.e.x / len);
    const double c = depth_phase_factor(xi);
    const glm::dvec2 xs = xi - c * edge.g;  // the face-shifted direction xi'
    const double zx = k * glm::dot(edge.e, xs);
    const double zy = k * len * glm::dot(m, xs);
    const double scale = edge.mask_length > len ? edge.mask_length / len : 1.0;
    MaskedAlphas al;
    if (remove_zeroth_order) {
        al = masked_alphas_sloped(zx, zy, scale, k * len * glm::length(xi));
    } else {
        al.alpha1 = alpha1(zx, zy);
        al.alpha2 = alpha2(zx, zy);
    }
    const double phase = k * (c * edge.z - glm::dot(xi, edge.v));
    const cdouble shift(std::cos(phase), std::sin(phase));
    const cdouble bracket =
        (edge.a - edge.b) * al.alpha1 + cdouble(0.0, 1.0) * (0.5 * (edge.a + edge.b)) * al.alpha2;
    return k * len * len * shift * bracket;
}

}  // namespace fsdiff::diffraction
