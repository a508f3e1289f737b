#include "tests/support/plane_quadrature.h"

#include <cmath>

namespace fsdiff::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
// 5-point Gauss-Legendre on [-1, 1].
constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                          0.9061798459386640};
constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                          0.4786286704993665, 0.2369268850561891};

double gauss_cell(const PlaneFunction& f, double r0, double r1, double t0, double t1) {
    double sum = 0.0;
    for (int i = 0; i < 5; ++i) {
        const double r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * kX[i];
        for (int j = 0; j < 5; ++j) {
            const double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * kX[j];
            sum += kW[i] * kW[j] * r * f({r * std::cos(t), r * std::sin(t)});
        }
    }
    return sum * 0.25 * (r1 - r0) * (t1 - t0);
}

double adapt(const PlaneFunction& f, double r0, double r1, double t0, double t1, double whole,
             double tol, int depth) {
    const double rm = 0.5 * (r0 + r1), tm = 0.5 * (t0 + t1);
    const double a = gauss_cell(f, r0, rm, t0, tm), b = gauss_cell(f, rm, r1, t0, tm),
                 c = gauss_cell(f, r0, rm, tm, t1), d = gauss_cell(f, rm, r1, tm, t1);
    const double parts = a + b + c + d;
    if (depth <= 0 || std::abs(parts - whole) <= tol)
        return parts;
    return adapt(f, r0, rm, t0, tm, a, 0.25 * tol, depth - 1) +
           adapt(f, rm, r1, t0, tm, b, 0.25 * tol, depth - 1) +
           adapt(f, r0, rm, tm, t1, c, 0.25 * tol, depth - 1) +
           adapt(f, rm, r1, tm, t1, d, 0.25 * tol, depth - 1);
}

}  // namespace

double integrate_polar_cell(const PlaneFunction& f, double r0, double r1, double t0, double t1,
                            double abs_tol, int max_depth) {
    return adapt(f, r0, r1, t0, t1, gauss_cell(f, r0, r1, t0, t1), abs_tol, max_depth);
}

std::vector<double> warped_radii(double r_max, double r_scale, int n_r) {
    std::vector<double> r(n_r + 1);
    const double s_max = std::asinh(r_max / r_scale);
    for (int i = 0; i <= n_r; ++i)
        r[i] = r_scale * std::sinh(s_max * i / n_r);
    r[n_r] = r_max;
    return r;
}

double integrate_disk(const PlaneFunction& f, double r_max, double r_scale, int n_r, int n_theta,
                      double abs_tol_per_cell, int max_depth) {
    const std::vector<double> r = warped_radii(r_max, r_scale, n_r);
    double sum = 0.0;
    for (int i = 0; i < n_r; ++i)
        for (int j = 0; j < n_theta; ++j)
            sum += integrate_polar_cell(f, r[i], r[i + 1], 2 * kPi * j / n_theta,
                                        2 * kPi * (j + 1) / n_theta, abs_tol_per_cell, max_depth);
    return sum;
}

}  // namespace fsdiff::test
