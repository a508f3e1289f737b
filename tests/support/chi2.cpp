#include "tests/support/chi2.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "tests/support/stats.h"

namespace fsdiff {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 6.283185307179586476925;
constexpr int kMaxIterations = 10'000'000;

// ------------------------------------------------------------- quadrature

// Gauss-Legendre nodes and weights on [-1, 1], found by Newton iteration on
// P_n from the Chebyshev-like initial guesses; exact for polynomials of
// degree 2n - 1.
template <int N>
struct GaussLegendre {
    std::array<double, N> x{}, w{};
    GaussLegendre() {
        const double pi = kTwoPi / 2.0;
        for (int i = 0; i < N; ++i) {
            double z = std::cos(pi * (i + 0.75) / (N + 0.5));
            double dp = 0.0;
            for (int it = 0; it < 100; ++it) {
                // Recurrence (k+1) P_{k+1} = (2k+1) z P_k - k P_{k-1}.
                double p0 = 1.0, p1 = z;
                for (int k = 1; k < N; ++k) {
                    const double p2 = ((2 * k + 1) * z * p1 - k * p0) / (k + 1);
                    p0 = p1;
                    p1 = p2;
                }
                dp = N * (z * p1 - p0) / (z * z - 1.0);
                const double step = p1 / dp;
                z -= step;
                if (std::abs(step) < 1e-16)
                    break;
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
    }
};

constexpr int kOrder = 5;
constexpr int kMaxDepth = 7;
constexpr double kRelTolerance = 1e-6;

const GaussLegendre<kOrder>& gauss_legendre() {
    static const GaussLegendre<kOrder> gl;
    return gl;
}

vec3 direction(double theta, double phi) {
    const double r = std::sin(theta);
    return vec3(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                static_cast<float>(std::cos(theta)));
}

using Integrand = std::function<double(const vec3&)>;

// Tensor-product rule over theta in [t0, t1], phi in [p0, p1], with
// dOmega = sin(theta) dtheta dphi. Cells are bounded by cos(theta) values,
// but the rule runs in theta: in (cos theta, phi) a smooth function of the
// direction has a sqrt(1 - z^2) singularity at the poles, which Gauss-Legendre
// handles badly; in theta it is smooth everywhere.
double gl_rect(const Integrand& f, double t0, double t1, double p0, double p1) {
    const auto& gl = gauss_legendre();
    const double tm = 0.5 * (t0 + t1), th = 0.5 * (t1 - t0);
    const double pm = 0.5 * (p0 + p1), ph = 0.5 * (p1 - p0);
    double sum = 0.0;
    for (int i = 0; i < kOrder; ++i) {
        const double theta = tm + th * gl.x[i];
        double row = 0.0;
        for (int j = 0; j < kOrder; ++j)
            row += gl.w[j] * f(direction(theta, pm + ph * gl.x[j]));
        sum += gl.w[i] * std::sin(theta) * row;
    }
    return sum * th * ph;
}

double adaptive_rect(const Integrand& f, double t0, double t1, double p0, double p1, double coarse,
                     double tol, int depth) {
    const double tm = 0.5 * (t0 + t1), pm = 0.5 * (p0 + p1);
    const double q[4] = {gl_rect(f, t0, tm, p0, pm), gl_rect(f, tm, t1, p0, pm),
                         gl_rect(f, t0, tm, pm, p1), gl_rect(f, tm, t1, pm, p1)};
    const double fine = q[0] + q[1] + q[2] + q[3];
    if (depth >= kMaxDepth || !std::isfinite(fine) ||
        std::abs(fine - coarse) <= std::max(tol, kRelTolerance * std::abs(fine))) {
        return fine;
    }
    // Splitting the tolerance keeps the cell's total error bound at tol.
    const double t = 0.25 * tol;
    return adaptive_rect(f, t0, tm, p0, pm, q[0], t, depth + 1) +
           adaptive_rect(f, tm, t1, p0, pm, q[1], t, depth + 1) +
           adaptive_rect(f, t0, tm, pm, p1, q[2], t, depth + 1) +
           adaptive_rect(f, tm, t1, pm, p1, q[3], t, depth + 1);
}

// The cell cos(theta) in [z0, z1], phi in [p0, p1].
double integrate_cell(const Integrand& f, double z0, double z1, double p0, double p1, double tol) {
    const double t0 = std::acos(std::clamp(z1, -1.0, 1.0)),
                 t1 = std::acos(std::clamp(z0, -1.0, 1.0));
    return adaptive_rect(f, t0, t1, p0, p1, gl_rect(f, t0, t1, p0, p1), tol, 0);
}

// Cell k = iz * phi_bins + ip covers z in [-1 + 2 iz / T, -1 + 2 (iz + 1) / T].
std::vector<double> integrate_cells(const Integrand& f, int theta_bins, int phi_bins, double tol) {
    std::vector<double> cells(static_cast<size_t>(theta_bins) * static_cast<size_t>(phi_bins));
    for (int iz = 0; iz < theta_bins; ++iz) {
        const double z0 = -1.0 + 2.0 * iz / theta_bins, z1 = -1.0 + 2.0 * (iz + 1) / theta_bins;
        for (int ip = 0; ip < phi_bins; ++ip) {
            const double p0 = kTwoPi * ip / phi_bins, p1 = kTwoPi * (ip + 1) / phi_bins;
            cells[static_cast<size_t>(iz) * phi_bins + ip] = integrate_cell(f, z0, z1, p0, p1, tol);
        }
    }
    return cells;
}

// ------------------------------------------------------ incomplete gamma

double log_gamma_prefactor(double a, double x) {
    return -x + a * std::log(x) - std::lgamma(a);
}

// P(a, x) by the series for the lower incomplete gamma function,
// gamma(a, x) = e^-x x^a sum_{n>=0} x^n / (a (a+1) ... (a+n)).
double gamma_p_series(double a, double x) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < kMaxIterations; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::abs(term) < std::abs(sum) * 1e-16) {
            return sum * std::exp(log_gamma_prefactor(a, x));
        }
    }
    return kNaN;
}

// Q(a, x) by its continued fraction (modified Lentz):
//   Q = e^-x x^a / Gamma(a) / (b_0 + c_1 / (b_1 + c_2 / (b_2 + ...))),
//   b_i = x + 2 i + 1 - a, c_i = -i (i - a).
double gamma_q_continued_fraction(double a, double x) {
    constexpr double tiny = 1e-300;
    double b = x + 1.0 - a;
    double c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < kMaxIterations; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny)
            d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny)
            c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        // 1e-15, not 1e-16: the spacing of doubles around 1 is 1.1e-16 / 2.2e-16,
        // so a tighter bound could only be met by delta == 1 exactly.
        if (std::abs(delta - 1.0) < 1e-15)
            return h * std::exp(log_gamma_prefactor(a, x));
    }
    return kNaN;
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
    return buf;
}

std::string describe(const vec3& w) {
    return format("(%.9g, %.9g, %.9g)", static_cast<double>(w.x), static_cast<double>(w.y),
                  static_cast<double>(w.z));
}

struct Cell {
    double expected;
    std::int64_t observed;
    int index;  // -1: the rejected-samples cell, -2: the pool
};

}  // namespace

double regularized_gamma_p(double a, double x) {
    if (!(a > 0.0) || !(x >= 0.0))
        return kNaN;
    if (x == 0.0)
        return 0.0;
    if (std::isinf(x))
        return 1.0;
    return x < a + 1.0 ? gamma_p_series(a, x) : 1.0 - gamma_q_continued_fraction(a, x);
}

double regularized_gamma_q(double a, double x) {
    if (!(a > 0.0) || !(x >= 0.0))
        return kNaN;
    if (x == 0.0)
        return 1.0;
    if (std::isinf(x))
        return 0.0;
    return x < a + 1.0 ? 1.0 - gamma_p_series(a, x) : gamma_q_continued_fraction(a, x);
}

double chi2_cdf(double x, double dof) {
    if (!(dof > 0.0) || std::isnan(x))
        return kNaN;
    return x <= 0.0 ? 0.0 : regularized_gamma_p(0.5 * dof, 0.5 * x);
}

double integrate_sphere(const std::function<double(const vec3&)>& f, int theta_bins, int phi_bins,
                        double cell_tolerance) {
    if (theta_bins < 1 || phi_bins < 1)
        return kNaN;
    double sum = 0.0;
    for (double c : integrate_cells(f, theta_bins, phi_bins, cell_tolerance))
        sum += c;
    return sum;
}

Chi2Result chi2_test_sphere(const DirectionSampler& sampler, const DirectionPdf& pdf,
                            int sample_count, int theta_bins, int phi_bins, double alpha,
                            int test_count, std::uint64_t seed) {
    Chi2Result result;
    result.threshold = sidak_threshold(alpha, test_count);
    if (sample_count < 1 || theta_bins < 2 || theta_bins % 2 != 0 || phi_bins < 1 ||
        !(result.threshold > 0.0)) {
        result.reason =
            "invalid arguments: need sample_count >= 1, even theta_bins >= 2, phi_bins >= 1, "
            "alpha in (0, 1), test_count >= 1";
        return result;
    }
    const double n = static_cast<double>(sample_count);

    // Expected counts. The wrapper records the first invalid pdf value met
    // during quadrature; integrating through it would hide it in a sum.
    std::string pdf_error;
    const Integrand checked_pdf = [&](const vec3& w) {
        const double p = pdf(w);
        if (!(p >= 0.0) || !std::isfinite(p)) {
            if (pdf_error.empty()) {
                pdf_error = format("pdf() returned %g", p) + " at " + describe(w);
            }
            return 0.0;
        }
        return p;
    };
    // A count error of 0.01 per cell is far below the sqrt(expected) noise.
    const std::vector<double> integrals =
        integrate_cells(checked_pdf, theta_bins, phi_bins, 0.01 / n);
    double total = 0.0;
    for (double c : integrals)
        total += c;
    result.pdf_integral = total;
    if (!pdf_error.empty()) {
        result.reason = pdf_error;
        return result;
    }
    if (total > 1.0 + 1e-3) {
        result.reason = format("pdf integrates to %.6f > 1 over the sphere", total);
        return result;
    }

    // Observed counts.
    std::vector<std::int64_t> observed(integrals.size(), 0);
    Rng rng(seed, 0);
    for (int s = 0; s < sample_count; ++s) {
        const std::optional<vec3> w = sampler(rng);
        if (!w) {
            ++result.rejected_samples;
            continue;
        }
        // Built only on failure: formatting every sample would dominate the run time.
        const auto where = [&] { return "sample " + std::to_string(s) + " " + describe(*w); };
        if (!is_finite(*w)) {
            result.reason = where() + " is not finite";
            return result;
        }
        const double len = std::sqrt(glm::dot(dvec3(*w), dvec3(*w)));
        if (std::abs(len - 1.0) > 1e-3) {
            result.reason = where() + format(" has length %.9g: not a direction", len);
            return result;
        }
        const double p = pdf(*w);
        if (!(p > 0.0) || !std::isfinite(p)) {
            result.reason =
                where() + format(" has pdf() = %g: the sampler produced it, so it must be > 0", p);
            return result;
        }
        const double z = std::clamp(static_cast<double>(w->z) / len, -1.0, 1.0);
        double phi = std::atan2(static_cast<double>(w->y), static_cast<double>(w->x));
        if (phi < 0.0)
            phi += kTwoPi;
        const int iz = std::min(theta_bins - 1, static_cast<int>((z + 1.0) * 0.5 * theta_bins));
        const int ip = std::min(phi_bins - 1, static_cast<int>(phi / kTwoPi * phi_bins));
        ++observed[static_cast<size_t>(iz) * phi_bins + ip];
    }

    // Cells, with the rejected samples as one more, then pooling.
    std::vector<Cell> cells;
    cells.reserve(integrals.size() + 1);
    for (size_t k = 0; k < integrals.size(); ++k) {
        if (integrals[k] <= 0.0 && observed[k] > 0) {
            const int iz = static_cast<int>(k) / phi_bins, ip = static_cast<int>(k) % phi_bins;
            result.reason = std::to_string(observed[k]) + " samples in cell (theta " +
                            std::to_string(iz) + ", phi " + std::to_string(ip) +
                            ") where the pdf integrates to 0";
            return result;
        }
        cells.push_back({n * integrals[k], observed[k], static_cast<int>(k)});
    }
    cells.push_back({n * std::max(0.0, 1.0 - total), result.rejected_samples, -1});

    Cell pool{0.0, 0, -2};
    std::vector<Cell> kept;
    for (const Cell& c : cells) {
        if (c.expected >= 5.0) {
            kept.push_back(c);
        } else {
            pool.expected += c.expected;
            pool.observed += c.observed;
        }
    }
    if (pool.expected > 0.0 || pool.observed > 0) {
        if (pool.expected >= 5.0 || kept.empty()) {
            kept.push_back(pool);
        } else {
            // Too small to stand alone: merge it into the smallest kept cell.
            auto smallest = std::min_element(
                kept.begin(), kept.end(),
                [](const Cell& a, const Cell& b) { return a.expected < b.expected; });
            smallest->expected += pool.expected;
            smallest->observed += pool.observed;
            smallest->index = -2;
        }
    }
    if (kept.size() < 2) {
        result.reason = "fewer than 2 cells expect >= 5 samples: use more samples or fewer cells";
        return result;
    }

    double chi2 = 0.0, worst = -1.0;
    const Cell* worst_cell = nullptr;
    for (const Cell& c : kept) {
        const double d = static_cast<double>(c.observed) - c.expected;
        const double contribution = d * d / c.expected;
        chi2 += contribution;
        if (contribution > worst) {
            worst = contribution;
            worst_cell = &c;
        }
    }
    result.chi2 = chi2;
    result.dof = static_cast<int>(kept.size()) - 1;
    result.p_value = regularized_gamma_q(0.5 * result.dof, 0.5 * chi2);
    result.passed = result.p_value >= result.threshold;
    if (!result.passed) {
        std::string cell_name;
        if (worst_cell->index == -1) {
            cell_name = "the rejected-samples cell";
        } else if (worst_cell->index == -2) {
            cell_name = "the pooled cell";
        } else {
            const int iz = worst_cell->index / phi_bins, ip = worst_cell->index % phi_bins;
            cell_name = format("cell cos(theta) in [%.4f, %.4f], phi in [%.4f, %.4f]",
                               -1.0 + 2.0 * iz / theta_bins, -1.0 + 2.0 * (iz + 1) / theta_bins,
                               kTwoPi * ip / phi_bins, kTwoPi * (ip + 1) / phi_bins);
        }
        result.reason = format("chi2 = %.6g with %g dof: p = %.3g < threshold %.3g", chi2,
                               static_cast<double>(result.dof), result.p_value, result.threshold) +
                        "; largest contribution from " + cell_name +
                        format(": observed %g, expected %.6g",
                               static_cast<double>(worst_cell->observed), worst_cell->expected);
    }
    return result;
}

}  // namespace fsdiff
