// make_lobe_tables: the sampling tables of the diffraction lobe (docs/ALGORITHM.md
// section 5), written as a C++ source file on stdout. CMake builds and runs
// it at build time (target fsdiff_make_lobe_tables -> generated/lobe_tables_data.cpp);
// it is deterministic, so the tables are reproducible bit for bit.
//
// What it tabulates, in the canonical coordinates zeta of one edge
// (edge_wave.h), with the mask fsdiff applies (src/diffraction/edge_wave.cpp,
// linked here, so the tables cannot drift from the lobe):
//   f1(zeta) = (1 - chi(|zeta|)) alpha1(zeta)^2,  f2(zeta) = (1 - chi(|zeta|)) alpha2(zeta)^2,
//   chi(r) = exp(-r^2 / 6).
// 1. Cell integrals of f1 and f2 over the quadrant [0, Z]^2 on an N x N grid
//    uniform in u = asinh(zeta / w) per axis (fine near the origin, where
//    the mask's hole and the first sinc lobes are, coarse in the 1/r tails).
//    Both functions are even in zeta_x and zeta_y, so the quadrant is the
//    whole table; a sampler picks the signs. Each cell: 6 x 6 Gauss-Legendre
//    in u with the Jacobian w cosh(u). The table covers the square
//    [-Z, Z]^2 and nothing beyond; its integrals T1, T2 (4 x the quadrant
//    sums) are what a sampler over this table normalises by.
// 2. The whole-plane constants for a piece of an edge whose mask is wider,
//    1 - chi(s |zeta|) with s = mask_length / |e| >= 1 (edge_wave.h):
//      S_t(s) = S_t(1) + int (chi(|zeta|) - chi(s |zeta|)) alpha_t^2 d^2zeta,
//    the increment by polar quadrature (it lives at |zeta| < 12, where
//    chi(12) = e^-24), for s = 2^(i/8), i = 0..96 (s up to 4096). S_t(1) is
//    the whole-plane value from tools/lobe_constants.cpp (an independent
//    program; recorded below), and tests/unit/lobe_tables_test.cpp checks it
//    against T_t and the analytic tail beyond the table.
#include <cmath>
#include <cstdio>
#include <vector>

#include "diffraction/edge_wave.h"
#include "diffraction/lobe_tables.h"

namespace {

using fsdiff::diffraction::alpha1;
using fsdiff::diffraction::alpha2;
using fsdiff::diffraction::masked_alphas;

constexpr int kN = fsdiff::diffraction::tables::kCells;  // cells per axis of the quadrant
constexpr double kWarp = 1.0;       // w: the grid is uniform in asinh(zeta / w)
constexpr double kExtent = 1000.0;  // Z: the table covers |zeta_x|, |zeta_y| <= Z
constexpr int kScaleSteps = fsdiff::diffraction::tables::kScaleSteps;  // s = 2^(i/8)

// Whole-plane constants for the mask exp(-|zeta|^2 / 6), tools/lobe_constants.cpp.
constexpr double kS1Plane = 0.0046126588;
constexpr double kS2Plane = 0.1245899603;

// P_n(t) and P_n'(t) by the three-term recurrence.
void legendre(int n, double t, double& p, double& dp) {
    double p0 = 1.0, p1 = t;
    for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    p = p1;
    dp = n * (t * p1 - p0) / (t * t - 1.0);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
    x.assign(n, 0.0);
    w.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
        double t = std::cos(fsdiff::kPiD * (i + 0.75) / (n + 0.5)), p = 0.0, dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            legendre(n, t, p, dp);
            const double dt = p / dp;
            t -= dt;
            if (std::abs(dt) < 1e-16)
                break;
        }
        legendre(n, t, p, dp);
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
}

// int (chi(r) - chi(s r)) alpha_t^2 d^2zeta over the plane (t = 1, 2), by
// polar quadrature over the quadrant times 4: geometric panels in r from
// 1e-7 to 12 (the difference of masks is ~ (s^2 - 1) r^2 / 6 at small r and
// below e^-24 beyond 12), 16 nodes each; 256 nodes in theta per quadrant.
void mask_increment(double s, double& d1, double& d2) {
    std::vector<double> gx, gw;
    gauss_legendre(16, gx, gw);
    d1 = d2 = 0.0;
    const int panels = 60;
    const double r_lo = 1e-7, r_hi = 12.0;
    const double ratio = std::pow(r_hi / r_lo, 1.0 / panels);
    const int n_theta = 256;
    for (int p = 0; p < panels; ++p) {
        const double a = r_lo * std::pow(ratio, p), b = a * ratio;
        for (int i = 0; i < 16; ++i) {
            const double r = 0.5 * (a + b) + 0.5 * (b - a) * gx[i];
            const double wr = 0.5 * (b - a) * gw[i] * r;
            const double dmask = std::exp(-r * r / 6.0) - std::exp(-(s * r) * (s * r) / 6.0);
            double sum1 = 0.0, sum2 = 0.0;
            for (int j = 0; j < n_theta; ++j) {
                const double th = (j + 0.5) * (0.5 * fsdiff::kPiD) / n_theta;  // midpoint rule
                const double zx = r * std::cos(th), zy = r * std::sin(th);
                const double a1 = alpha1(zx, zy), a2 = alpha2(zx, zy);
                sum1 += a1 * a1;
                sum2 += a2 * a2;
            }
            const double wt = (0.5 * fsdiff::kPiD) / n_theta;
            d1 += 4.0 * wr * dmask * sum1 * wt;
            d2 += 4.0 * wr * dmask * sum2 * wt;
        }
    }
    // Below r_lo: alpha1^2 is bounded and alpha2^2 ~ 1/(4 pi^2 r^2) sin^2; the
    // masks differ by (s^2 - 1) r^2 / 6, so the omitted part is ~1e-15 at most.
}

}  // namespace

int main() {
    std::vector<double> gx, gw;
    gauss_legendre(6, gx, gw);
    const double u_max = std::asinh(kExtent / kWarp);
    const double du = u_max / kN;
    std::vector<double> f1(kN * kN), f2(kN * kN);
    double t1 = 0.0, t2 = 0.0;
    for (int iy = 0; iy < kN; ++iy)
        for (int ix = 0; ix < kN; ++ix) {
            double c1 = 0.0, c2 = 0.0;
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 6; ++b) {
                    const double ux = (ix + 0.5 + 0.5 * gx[a]) * du;
                    const double uy = (iy + 0.5 + 0.5 * gx[b]) * du;
                    const double zx = kWarp * std::sinh(ux), zy = kWarp * std::sinh(uy);
                    const double jac = kWarp * std::cosh(ux) * kWarp * std::cosh(uy);
                    const double w = 0.25 * gw[a] * gw[b] * du * du * jac;
                    const auto m = masked_alphas(zx, zy, 1.0);
                    c1 += w * m.alpha1 * m.alpha1;
                    c2 += w * m.alpha2 * m.alpha2;
                }
            f1[iy * kN + ix] = c1;
            f2[iy * kN + ix] = c2;
            t1 += 4.0 * c1;
            t2 += 4.0 * c2;
        }

    std::printf("// Generated by tools/make_lobe_tables.cpp; do not edit.\n");
    std::printf("#include \"diffraction/lobe_tables.h\"\n\n");
    std::printf("namespace fsdiff::diffraction::tables {\n\n");
    std::printf("const double kWarp = %.17g;\n", kWarp);
    std::printf("const double kExtent = %.17g;\n", kExtent);
    std::printf("const double kSquareIntegral[2] = {%.17g, %.17g};\n", t1, t2);
    std::printf("const double kPlaneIntegral[2] = {%.17g, %.17g};\n", kS1Plane, kS2Plane);
    for (int t = 0; t < 2; ++t) {
        const std::vector<double>& f = t == 0 ? f1 : f2;
        std::printf("const float kQuadrantCells%d[%d] = {\n", t + 1, kN * kN);
        for (int i = 0; i < kN * kN; ++i)
            std::printf("%.9g,%s", f[i], (i % 8 == 7) ? "\n" : "");
        std::printf("};\n");
    }
    std::printf("const double kPlaneIntegralByScale[2][%d] = {\n", kScaleSteps + 1);
    std::vector<double> d1(kScaleSteps + 1), d2(kScaleSteps + 1);
    for (int i = 0; i <= kScaleSteps; ++i)
        mask_increment(std::exp2(i / 8.0), d1[i], d2[i]);
    for (int t = 0; t < 2; ++t) {
        std::printf("{");
        for (int i = 0; i <= kScaleSteps; ++i)
            std::printf("%.12g,%s", (t == 0 ? kS1Plane + d1[i] : kS2Plane + d2[i]),
                        (i % 6 == 5) ? "\n" : "");
        std::printf("},\n");
    }
    std::printf("};\n\n}  // namespace fsdiff::diffraction::tables\n");
    return 0;
}
