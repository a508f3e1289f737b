// lobe_constants: the lobe normalisation constants of docs/ALGORITHM.md section 5
// (supplemental S2.34-S2.37), computed independently of src/diffraction.
//
//   S1  = int_{R^2} (1 - chi) alpha1^2 d^2zeta,   S2 = int (1 - chi) alpha2^2,
//   S12 = int (1 - chi) alpha1 alpha2,            chi = exp(-|zeta|^2 / s),
//   alpha1 = zy / (2 pi |zeta|^2 zx) (cos(zx/2) - sinc(zx/2)),
//   alpha2 = zy / (2 pi |zeta|^2) sinc(zx/2),
// for the stated mask s = 6 and for s = 7.8, over disks |zeta| <= R and the
// whole plane.
//
// How.
// 1. Polar quadrature of the disks (quarter plane times 4; both integrands
//    are even in zx and zy). Composite Gauss-Legendre in r (panels of width
//    dr) and, for each r, in theta with panel ends theta_k = acos(k dx / r):
//    equal steps in zx = r cos(theta), so the oscillation in zx is resolved
//    and the nodes crowd into the 1/r-wide wedge around the zy axis where
//    the slowly decaying part of the integrand lives. Error estimate: base
//    run (16 nodes, dr = 1, dx = pi) against fine run (24 nodes, dr = 1/2,
//    dx = pi/2); they agree to ~1e-17.
// 2. Tail, derived analytically. With u = cos(theta) the angular integrals
//    are J(r) = 2 int_{-1}^{1} sqrt(1-u^2) h(r u) du, h = sinc^2(x/2) or g^2
//    (g = (cos(x/2) - sinc(x/2))/x = -j1(x/2)/2, int_R g^2 = pi/6,
//    int_R sinc^2(x/2) = 2 pi, int_{-1}^{1} (sqrt(1-u^2)-1)/u^2 = 2 - pi):
//      alpha2: J = 4 pi / r - 4 pi / r^2 + oscillatory,
//      alpha1: J = (pi/3) / r - pi / r^2 + O(r^-4) + oscillatory,
//    and the radial density is J / (4 pi^2 r), so
//      int_{|zeta|>R} (1-chi) alpha2^2 = 1/(pi R)    - 1/(2 pi R^2) + O(R^-4),
//      int_{|zeta|>R} (1-chi) alpha1^2 = 1/(12 pi R) - 1/(8 pi R^2) + O(R^-4)
//    (the mask is exp(-R^2/s)-close to 1 there). A fit S(R) = Sinf - c/R -
//    d/R^2 to R = 100, 300, 1000 returns these c and d to 5-7 digits.
// 3. Independent whole-plane check in Cartesian form: the zy integral at
//    fixed zx is done in closed form (derivation at i_s() below), leaving a
//    1/x^3-decaying 1-D integral in zx (Gauss-Legendre panels of pi/2 up to
//    2 pi 10^4 plus analytic tail).
// Tests: the closed-form zy integral against direct quadrature (1e-15), and
// the polar scheme on sinc^2(zx/2) exp(-|zeta|^2/sigma^2), whose integral
// 2 pi^(3/2) sigma erf(sigma/2) - 4 pi (1 - exp(-sigma^2/4)) is known
// (relative error 1e-15 for sigma = 30, 100).
//
// S12 = 0 exactly: alpha1 is odd in zx (g is odd, zy/|zeta|^2 is even in
// zx), alpha2 and chi are even, and the integral converges absolutely, so
// the integrand cancels between zx and -zx on the plane and on every disk.
// The half plane zx > 0 alone gives -0.0075769 (s = 6), -0.0072415 (s = 7.8).
//
// Measured (g++ -O2, ~1.5 min). Quadrature error ~1e-17; the spread of
// S(R) + tail(R) over R = 100..1000 and the agreement with the Cartesian
// form are both <= 1e-10, so all digits shown are significant:
//
//   s = 6      S1(R)          S2(R)            s = 7.8   S1(R)          S2(R)
//   R = 10     0.0023596092   0.0943459992               0.0022685761   0.0851210943
//   R = 30     0.0037726839   0.1141564271               0.0036816506   0.1049315195
//   R = 100    0.0043513795   0.1214227770               0.0042603462   0.1121978694
//   R = 300    0.0045246815   0.1235306958               0.0044336483   0.1143057882
//   R = 1000   0.0045861728   0.1242718096               0.0044951395   0.1150469020
//   plane      0.0046126588   0.1245899603               0.0045216256   0.1153650527
//
// Paper (seed): S1 = 0.0045255, S2 = 0.11488. The stated mask s = 6 misses
// them by +1.9 % and +8.5 % (and no disk truncation of it fits both: the R
// that gives S2 = 0.11488, R ~ 33, gives S1 ~ 0.0038). s = 7.8 comes close
// (-0.09 %, +0.42 %) but not to the printed digits: S1 alone needs
// s = 7.721, S2 alone s = 7.910; no single Gaussian width gives both.
//
// Build: g++ -O2 -std=c++17 tools/lobe_constants.cpp -o /tmp/lobe_constants
// (standalone, not part of the CMake build).
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846264338327950288;

// ---------------------------------------------------------------------------
// Gauss-Legendre rule on [-1, 1] (Newton on the three-term recurrence).
struct Rule {
    std::vector<double> x, w;
};

Rule gauss_legendre(int n) {
    Rule rule;
    rule.x.resize(n);
    rule.w.resize(n);
    for (int i = 0; i < n; ++i) {
        long double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
        long double dp = 0.0L;
        for (int it = 0; it < 100; ++it) {
            long double p0 = 1.0L, p1 = z;
            for (int k = 2; k <= n; ++k) {
                long double p2 = ((2.0L * k - 1.0L) * z * p1 - (k - 1.0L) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0L);
            long double dz = p1 / dp;
            z -= dz;
            if (std::fabs(static_cast<double>(dz)) < 1e-19)
                break;
        }
        rule.x[i] = static_cast<double>(z);
        rule.w[i] = static_cast<double>(2.0L / ((1.0L - z * z) * dp * dp));
    }
    return rule;
}

// ---------------------------------------------------------------------------
// The auxiliary functions (own implementation, independent of edge_wave.cpp).
// alpha1 = zy / (2 pi |z|^2) * g(zx),  g(x) = (cos(x/2) - sinc(x/2)) / x
// alpha2 = zy / (2 pi |z|^2) * sinc(x/2)
double sinc(double x) {
    if (std::fabs(x) < 1e-4)
        return 1.0 - x * x / 6.0;
    return std::sin(x) / x;
}

// g(x) = (cos t - sin t / t) / (2 t), t = x / 2;  = -j1(t) / 2.
// Series: cos t - sin t / t = sum_{n>=1} (-1)^n 2n t^(2n) / (2n+1)!.
double g_fun(double x) {
    double t = 0.5 * x;
    if (std::fabs(t) < 0.5) {
        double t2 = t * t, term = 1.0, sum = 0.0;
        double fact = 1.0;  // (2n+1)!
        for (int n = 1; n <= 9; ++n) {
            term *= -t2;
            fact *= (2.0 * n) * (2.0 * n + 1.0);
            sum += term * (2.0 * n) / fact;
        }
        return sum / (2.0 * t);
    }
    return (std::cos(t) - std::sin(t) / t) / (2.0 * t);
}

// ---------------------------------------------------------------------------
// Polar quadrature over the quarter disk 0 <= theta <= pi/2, 0 <= r <= R,
// of f(r, theta) (already including the Jacobian r and any symmetry factor).
// f returns N values at once. Outer: composite Gauss-Legendre in r, panels
// of width dr. Inner: composite Gauss-Legendre in theta with panel ends at
// theta_k = acos(k dx / r), i.e. panels of constant width dx in x = r cos
// theta (so every oscillation of h(r cos theta) is resolved, the panels
// crowd near theta = pi/2 like 1/r, and the sqrt end-point behaviour at
// theta = 0 is absent since the integrand is smooth in theta); panels are
// further capped at pi/16 in theta. Returns the cumulative integrals at the
// requested radii (each a multiple of dr).
template <int N, class F>
std::vector<std::array<double, N>> polar_quarter(const Rule& rr, const Rule& rt, double dr,
                                                 double dx, const std::vector<double>& radii, F f) {
    std::vector<std::array<double, N>> out;
    std::array<long double, N> acc{};
    double rmax = radii.back();
    size_t next = 0;
    long npanel = std::lround(rmax / dr);
    std::vector<double> th_edges;
    for (long ip = 0; ip < npanel; ++ip) {
        double r0 = ip * dr, r1 = (ip + 1) * dr;
        std::array<long double, N> pan{};
        for (size_t ir = 0; ir < rr.x.size(); ++ir) {
            double r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * rr.x[ir];
            double wr = 0.5 * (r1 - r0) * rr.w[ir];
            // theta panel edges
            th_edges.clear();
            long k = static_cast<long>(std::ceil(r / dx));
            th_edges.push_back(kPi / 2);  // x = 0
            for (long j = 1; j < k; ++j)
                th_edges.push_back(std::acos(j * dx / r));
            th_edges.push_back(0.0);  // x = r
            std::array<long double, N> inner{};
            for (size_t e = 0; e + 1 < th_edges.size(); ++e) {
                double ta = th_edges[e + 1], tb = th_edges[e];
                int nsub = static_cast<int>(std::ceil((tb - ta) / (kPi / 16)));
                for (int s = 0; s < nsub; ++s) {
                    double a = ta + (tb - ta) * s / nsub, b = ta + (tb - ta) * (s + 1) / nsub;
                    for (size_t it = 0; it < rt.x.size(); ++it) {
                        double th = 0.5 * (a + b) + 0.5 * (b - a) * rt.x[it];
                        double wt = 0.5 * (b - a) * rt.w[it];
                        std::array<double, N> v = f(r, th);
                        for (int q = 0; q < N; ++q)
                            inner[q] += wt * v[q];
                    }
                }
            }
            for (int q = 0; q < N; ++q)
                pan[q] += wr * inner[q];
        }
        for (int q = 0; q < N; ++q)
            acc[q] += pan[q];
        while (next < radii.size() && std::fabs(r1 - radii[next]) < 1e-9 * dr) {
            std::array<double, N> o;
            for (int q = 0; q < N; ++q)
                o[q] = static_cast<double>(acc[q]);
            out.push_back(o);
            ++next;
        }
    }
    return out;
}

// ---------------------------------------------------------------------------
// Whole-plane semi-analytic Cartesian form (independent check). For fixed
// x = zeta_x the zeta_y integral is done in closed form:
//   I_s(x) = int_R (1 - exp(-(x^2+y^2)/s)) y^2 / (x^2+y^2)^2 dy
//          = pi erf(x sqrt c) / (2x) + sqrt(pi c) exp(-c x^2) - pi c x erfc(x sqrt c),
// c = 1/s, x > 0 (from (1-chi)/r^4 = int_0^c du int_0^inf dv exp(-(u+v) r^2)).
// Then S = 1/(2 pi^2) int_0^inf h(x) I_s(x) dx, h = g^2 or sinc^2(x/2);
// the x-integrand decays like 1/x^3 and is integrated to X = 2 pi 10^4 by
// Gauss-Legendre panels of width pi/2, plus its non-oscillatory tail
// (1/(4 pi)) int_X^inf h/x = 1/(16 pi X^2) (alpha1), 1/(4 pi X^2) (alpha2).
double i_s(double x, double s) {
    double c = 1.0 / s, sc = std::sqrt(c);
    return kPi * std::erf(x * sc) / (2.0 * x) + std::sqrt(kPi * c) * std::exp(-c * x * x) -
           kPi * c * x * std::erfc(x * sc);
}

// Direct check of i_s: y = x tan(phi), 0 < phi < pi/2, integrand smooth.
double i_s_direct(double x, double s, const Rule& rl) {
    long double sum = 0.0L;
    const int np = 400;
    for (int p = 0; p < np; ++p) {
        double a = 0.5 * kPi * p / np, b = 0.5 * kPi * (p + 1) / np;
        for (size_t i = 0; i < rl.x.size(); ++i) {
            double phi = 0.5 * (a + b) + 0.5 * (b - a) * rl.x[i];
            double w = 0.5 * (b - a) * rl.w[i];
            double r2 = x * x / (std::cos(phi) * std::cos(phi));
            // dy = x / cos^2 phi dphi; y^2/r^4 = sin^2 phi cos^2 phi / x^2
            double val = -std::expm1(-r2 / s) * std::sin(phi) * std::sin(phi) / x;
            sum += w * val;
        }
    }
    return static_cast<double>(2.0L * sum);
}

struct Cart {
    double s1, s2, h12;  // h12 = half-plane (zeta_x > 0) integral of (1-chi) a1 a2
};

Cart cartesian_whole(double s, const Rule& rl) {
    const double X = 2.0 * kPi * 1e4, dx = 0.5 * kPi;
    long n = std::lround(X / dx);
    long double a1 = 0, a2 = 0, a12 = 0;
    for (long p = 0; p < n; ++p) {
        double a = p * dx, b = (p + 1) * dx;
        long double q1 = 0, q2 = 0, q12 = 0;
        for (size_t i = 0; i < rl.x.size(); ++i) {
            double x = 0.5 * (a + b) + 0.5 * (b - a) * rl.x[i];
            double w = 0.5 * (b - a) * rl.w[i] * i_s(x, s);
            double g = g_fun(x), sn = sinc(0.5 * x);
            q1 += w * g * g;
            q2 += w * sn * sn;
            q12 += w * g * sn;
        }
        a1 += q1;
        a2 += q2;
        a12 += q12;
    }
    Cart c;
    c.s1 = static_cast<double>(a1) / (2.0 * kPi * kPi) + 1.0 / (16.0 * kPi * X * X);
    c.s2 = static_cast<double>(a2) / (2.0 * kPi * kPi) + 1.0 / (4.0 * kPi * X * X);
    c.h12 = static_cast<double>(a12) / (4.0 * kPi * kPi);
    return c;
}

// Analytic tails int_{|zeta|>R} (mask ~ 1 there, exp(-R^2/s) negligible):
//   S1: 1/(12 pi R) - 1/(8 pi R^2) + O(R^-4)
//   S2: 1/(pi R)    - 1/(2 pi R^2) + O(R^-4)   (oscillatory remainders)
double tail1(double R) {
    return 1.0 / (12.0 * kPi * R) - 1.0 / (8.0 * kPi * R * R);
}
double tail2(double R) {
    return 1.0 / (kPi * R) - 1.0 / (2.0 * kPi * R * R);
}

// Solve S(R_i) = Sinf - c/R_i - d/R_i^2 for three radii (Cramer).
void fit3(const double* R, const double* S, double* sinf, double* c, double* d) {
    double m[3][3], det = 0;
    for (int i = 0; i < 3; ++i) {
        m[i][0] = 1.0;
        m[i][1] = -1.0 / R[i];
        m[i][2] = -1.0 / (R[i] * R[i]);
    }
    auto det3 = [](double a[3][3]) {
        return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    det = det3(m);
    double res[3];
    for (int col = 0; col < 3; ++col) {
        double t[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                t[i][j] = (j == col) ? S[i] : m[i][j];
        res[col] = det3(t) / det;
    }
    *sinf = res[0];
    *c = res[1];
    *d = res[2];
}

}  // namespace

int main() {
    const Rule g16 = gauss_legendre(16), g24 = gauss_legendre(24), g32 = gauss_legendre(32);
    const double masks[2] = {6.0, 7.8};

    // ---- Check 1: closed form of I_s(x) against direct quadrature.
    std::printf("Check 1: closed-form zeta_y integral I_s(x) vs direct quadrature\n");
    for (double s : masks)
        for (double x : {0.05, 0.7, 5.0}) {
            double a = i_s(x, s), b = i_s_direct(x, s, g32);
            std::printf("  s=%.1f x=%5.2f  closed %.15f  direct %.15f  rel %.1e\n", s, x, a, b,
                        std::fabs(a - b) / b);
        }

    // ---- Check 2: polar quadrature on a test integrand with a closed form,
    // f = sinc^2(zeta_x/2) exp(-|zeta|^2/sigma^2) (oscillatory in zeta_x,
    // concentrated in a 1/r wedge around the zeta_y axis at large r):
    // int_R2 f = 2 pi^(3/2) sigma erf(sigma/2) - 4 pi (1 - exp(-sigma^2/4)).
    std::printf("\nCheck 2: polar quadrature, test f = sinc^2(zx/2) exp(-|z|^2/sigma^2)\n");
    for (double sigma : {30.0, 100.0}) {
        double exact = 2.0 * std::pow(kPi, 1.5) * sigma * std::erf(sigma / 2) -
                       4.0 * kPi * (1.0 - std::exp(-sigma * sigma / 4));
        std::vector<double> radii = {10.0 * sigma};
        auto f = [sigma](double r, double th) {
            double sn = sinc(0.5 * r * std::cos(th));
            return std::array<double, 1>{4.0 * r * std::exp(-r * r / (sigma * sigma)) * sn * sn};
        };
        double lo = polar_quarter<1>(g16, g16, 1.0, kPi, radii, f).back()[0];
        double hi = polar_quarter<1>(g24, g24, 0.5, 0.5 * kPi, radii, f).back()[0];
        std::printf("  sigma=%5.0f exact %.12f  base %.12f (rel %.1e)  fine %.12f (rel %.1e)\n",
                    sigma, exact, lo, (lo - exact) / exact, hi, (hi - exact) / exact);
    }

    // ---- Main computation: disk-restricted constants by polar quadrature.
    const std::vector<double> radii = {10, 30, 100, 300, 1000};
    // values per mask: S1, S2 and H12 = the cross term over the half disk
    // zeta_x > 0 (2 quarters; the full-disk S12 is 0 by parity).
    auto f = [&masks](double r, double th) {
        double c = std::cos(th), sn = std::sin(th);
        double x = r * c;
        double g = g_fun(x), sc = sinc(0.5 * x);
        double ang = sn * sn / (kPi * kPi * r);  // 4 * sin^2 / (4 pi^2 r^2) * r
        std::array<double, 6> v;
        for (int m = 0; m < 2; ++m) {
            double w = -std::expm1(-r * r / masks[m]) * ang;
            v[3 * m + 0] = w * g * g;
            v[3 * m + 1] = w * sc * sc;
            v[3 * m + 2] = 0.5 * w * g * sc;  // half plane zeta_x > 0 = 2 quarters
        }
        return v;
    };
    auto base = polar_quarter<6>(g16, g16, 1.0, kPi, radii, f);
    auto fine = polar_quarter<6>(g24, g24, 0.5, 0.5 * kPi, radii, f);

    for (int m = 0; m < 2; ++m) {
        double s = masks[m];
        Cart cl = cartesian_whole(s, g16), ch = cartesian_whole(s, g24);
        std::printf("\n=== mask chi = exp(-|zeta|^2/%.1f) ===\n", s);
        std::printf("%6s  %-14s %-8s %-14s  %-14s %-8s %-14s  %-12s\n", "R", "S1(disk)", "qerr",
                    "S1(R)+tail", "S2(disk)", "qerr", "S2(R)+tail", "H12(disk)");
        for (size_t i = 0; i < radii.size(); ++i) {
            double R = radii[i];
            double s1 = fine[i][3 * m], s2 = fine[i][3 * m + 1], h12 = fine[i][3 * m + 2];
            double e1 = std::fabs(fine[i][3 * m] - base[i][3 * m]);
            double e2 = std::fabs(fine[i][3 * m + 1] - base[i][3 * m + 1]);
            std::printf("%6.0f  %.10f %.1e  %.10f  %.10f %.1e  %.10f  %+.6e\n", R, s1, e1,
                        s1 + tail1(R), s2, e2, s2 + tail2(R), h12);
        }
        double Rf[3] = {radii[2], radii[3], radii[4]};
        double S1f[3] = {fine[2][3 * m], fine[3][3 * m], fine[4][3 * m]};
        double S2f[3] = {fine[2][3 * m + 1], fine[3][3 * m + 1], fine[4][3 * m + 1]};
        double i1, c1, d1, i2, c2, d2;
        fit3(Rf, S1f, &i1, &c1, &d1);
        fit3(Rf, S2f, &i2, &c2, &d2);
        std::printf("fit S(R) = Sinf - c/R - d/R^2 on R = 100, 300, 1000:\n");
        std::printf(
            "  S1: Sinf %.10f  c %.7f (analytic 1/(12pi) = %.7f)  d %.5f (-1/(8pi) = "
            "%.5f)\n",
            i1, c1, 1.0 / (12 * kPi), d1, -1.0 / (8 * kPi));
        std::printf("  S2: Sinf %.10f  c %.7f (analytic 1/pi = %.7f)  d %.5f (-1/(2pi) = %.5f)\n",
                    i2, c2, 1.0 / kPi, d2, -1.0 / (2 * kPi));
        std::printf("Cartesian semi-analytic whole plane (GL24; |GL24-GL16|):\n");
        std::printf("  S1 %.10f (%.1e)  S2 %.10f (%.1e)  H12(zeta_x>0) %+.10f\n", ch.s1,
                    std::fabs(ch.s1 - cl.s1), ch.s2, std::fabs(ch.s2 - cl.s2), ch.h12);
        std::printf("  S12 = H12 - H12 = 0 exactly (integrand odd in zeta_x)\n");
        std::printf("  S2/S1 = %.4f\n", ch.s2 / ch.s1);
    }

    // ---- Which Gaussian width s reproduces each of the paper's constants?
    // Whole-plane S(s) is monotone decreasing in s; bisection on the
    // Cartesian form.
    std::printf("\nWidth s of exp(-|zeta|^2/s) reproducing the paper's whole-plane values:\n");
    const double paper[2] = {0.0045255, 0.11488};
    for (int k = 0; k < 2; ++k) {
        double lo = 6.0, hi = 10.0;
        for (int it = 0; it < 40; ++it) {
            double mid = 0.5 * (lo + hi);
            Cart c = cartesian_whole(mid, g16);
            double v = (k == 0) ? c.s1 : c.s2;
            if (v > paper[k])
                lo = mid;
            else
                hi = mid;
        }
        double s = 0.5 * (lo + hi);
        Cart c = cartesian_whole(s, g16);
        std::printf("  %s = %.7g  needs s = %.4f  (then S1 = %.7f, S2 = %.6f)\n",
                    k == 0 ? "S1" : "S2", paper[k], s, c.s1, c.s2);
    }
    return 0;
}
