// The far field of a slit and of a double slit, rendered by light tracing
// onto an irradiance plane: a narrow beam (a spot light 100 m away) through
// slits in an opaque screen, the plane 200 m behind it (the far field: 1.3e3
// w^2 / lambda for the slit of width w = sigma / 2). The reference is the
// exact Fraunhofer pattern of the Gaussian beam (averaged over where the
// beam's rays hit the screen). The rendered fringe minima must lie within
// 1 % of sin(theta) = m lambda / w (slit) or (m + 1/2) lambda / s (double
// slit, centres s apart) of the exact pattern's by the same fit, whose own
// minima lie within 1 % of those; and the profile must lie within 5 %
// (energy-weighted) of that pattern (docs/DIFFRACTION.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <utility>
#include <vector>

#include "fsdiff/render.h"
#include "render/light.h"
#include "tests/support/fraunhofer_reference.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

constexpr double kLambda = 1e-3;         // m
constexpr double kSigma = 25 * kLambda;  // m
constexpr double kScreen = 0.3;          // the screen's half-size, m
constexpr double kDistance = 200;        // screen to plane, m
constexpr double kBeamRadius = 0.11;     // where the spot's rays meet the screen, m

// The least-squares vertex of a parabola through (x_i, y_i).
double parabola_vertex(const std::vector<double>& x, const std::vector<double>& y) {
    // Fit y = a + b t + c t^2 with t = x - x_mean.
    double xm = 0;
    for (double v : x)
        xm += v / static_cast<double>(x.size());
    double s[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double t = x[i] - xm;
        double p = 1;
        for (int k = 0; k < 5; ++k, p *= t)
            s[k] += p;
        r[0] += y[i];
        r[1] += y[i] * t;
        r[2] += y[i] * t * t;
    }
    // Normal equations [s0 s1 s2; s1 s2 s3; s2 s3 s4] (a b c) = r, by Cramer.
    const auto det3 = [](double a, double b, double c, double d, double e, double f, double g,
                         double h, double i) {
        return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    };
    const double d = det3(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
    const double db = det3(s[0], r[0], s[2], s[1], r[1], s[3], s[2], r[2], s[4]);
    const double dc = det3(s[0], s[1], r[0], s[1], s[2], r[1], s[2], s[3], r[2]);
    return xm - 0.5 * (db / d) / (dc / d);
}

// The screen's opaque parts between the gaps, as [x0, x1] ranges (m).
std::vector<std::pair<double, double>> opaque_parts(
    const std::vector<std::pair<double, double>>& gaps) {
    std::vector<std::pair<double, double>> parts;
    double from = -kScreen;
    for (const auto& [g0, g1] : gaps) {
        parts.emplace_back(from, g0);
        from = g1;
    }
    parts.emplace_back(from, kScreen);
    return parts;
}

// The rendered and the exact power per cell of a plane of `cells` cells
// over |theta| <= max_angle, with each cell's mean direction cosine.
struct FarField {
    std::vector<double> xi, power, reference;
    RenderStats stats;
    std::function<double(double)> exact;  ///< the exact pattern per unit xi
};

FarField render_far_field(const std::vector<std::pair<double, double>>& gaps, int cells,
                          double max_angle, int spp) {
    test::SceneBuilder b;
    const int screen = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(screen);
    b.data().materials[static_cast<std::size_t>(screen)].reflectance_hint = 0.0f;
    const auto parts = opaque_parts(gaps);
    for (const auto& [x0, x1] : parts)
        b.slab_solid({static_cast<float>(x0), static_cast<float>(x1)},
                     {static_cast<float>(-kScreen), static_cast<float>(kScreen)}, -1e-4f, 0,
                     screen);
    const float cone = static_cast<float>(std::atan(kBeamRadius / 100.0));
    b.data().lights.push_back(
        make_spot_light(vec3(0, 0, -100), vec3(0, 0, 1), Spectrum(1.0f), cone, cone));
    const double half_width = kDistance * std::tan(max_angle);
    // 12 m along the slits: the whole beam in that direction.
    IrradiancePlaneDesc& plane = b.irradiance_plane("far", {0, 0, kDistance}, {0, 0, -1}, {0, 1, 0},
                                                    {2 * half_width, 12}, {cells, 1});
    plane.hemisphere = true;
    plane.light_tracing = true;
    b.data().defaults.diffraction.wavelength_m = kLambda;
    // The settings at which the lobe is within 5 % of the exact integral
    // (docs/DIFFRACTION.md): edges <= sigma / 2, and R_f = 4 sigma, which
    // holds both slits of the double slit.
    b.data().defaults.diffraction.footprint_sigmas = 4;
    b.data().defaults.diffraction.max_edge_over_sigma = 0.5;
    const auto scene = b.build();
    RenderSettings s;
    s.irradiance_plane = "far";
    s.spp = spp;
    s.max_depth = 1;
    FarField out;
    const Image img = render(*scene, s, &out.stats);

    const double k = 2 * M_PI / kLambda;
    // The exact Fraunhofer pattern (along the slits' normal, integrated
    // along them) of the beam hitting the screen at p_x, normalised by the
    // power the screen intercepts, averaged over the beam's uniform disc.
    out.exact = [parts, gaps, k](double x) {
        double sum = 0, weights = 0;
        const int n = 200;
        for (int i = 0; i < n; ++i) {
            const double px = -kBeamRadius + (i + 0.5) * 2 * kBeamRadius / n;
            bool through = false;
            for (const auto& [g0, g1] : gaps)
                through = through || (px > g0 && px < g1);
            if (through)
                continue;  // through a slit: not diffracted
            const double rho = std::sqrt(kBeamRadius * kBeamRadius - px * px);
            std::complex<double> psi = 0;
            double intercepted = 0;
            for (const auto& [x0, x1] : parts) {
                psi += test::psi_rectangle(x0 - px, x1 - px, -1, 1, 0, k, kSigma, {x, 0});
                intercepted += 0.5 * (std::erf((x1 - px) / (std::sqrt(2.0) * kSigma)) -
                                      std::erf((x0 - px) / (std::sqrt(2.0) * kSigma)));
            }
            sum += rho * std::norm(psi) / (std::sqrt(2 * M_PI) * kSigma * intercepted);
            weights += rho;
        }
        return sum / weights;
    };
    out.xi.resize(static_cast<std::size_t>(cells));
    out.power.resize(static_cast<std::size_t>(cells));
    out.reference.resize(static_cast<std::size_t>(cells));
    for (int i = 0; i < cells; ++i) {
        const auto c = static_cast<std::size_t>(i);
        const double x0 = -half_width + 2 * half_width * i / cells;
        const double x1 = x0 + 2 * half_width / cells;
        const double xi0 = x0 / std::hypot(x0, kDistance), xi1 = x1 / std::hypot(x1, kDistance);
        out.xi[c] = 0.5 * (xi0 + xi1);
        out.power[c] = static_cast<double>(img.at(i, 0, 0)) * (x1 - x0) * 12;
        double r = 0;
        for (int q = 0; q < 4; ++q)
            r += out.exact(xi0 + (q + 0.5) * (xi1 - xi0) / 4) * (xi1 - xi0) / 4;
        out.reference[c] = r;
    }
    return out;
}

// A minimum near `expected`: a parabola fitted to the cells within
// `window` of it, rendered and exact. The fit is biased by the pattern's
// asymmetry about a minimum, so the rendered minimum is compared with the
// same fit of the exact pattern, and the exact pattern's own minimum (on a
// fine grid) with `expected`.
void check_minimum(const FarField& f, double expected, double window) {
    std::vector<double> x, y, yr;
    for (std::size_t i = 0; i < f.xi.size(); ++i)
        if (std::abs(f.xi[i] - expected) < window) {
            x.push_back(f.xi[i]);
            y.push_back(f.power[i]);
            yr.push_back(f.reference[i]);
        }
    const double found = parabola_vertex(x, y), found_exact = parabola_vertex(x, yr);
    double true_min = expected, lowest = 1e300;
    for (int j = -600; j <= 600; ++j) {
        const double t = expected + window * j / 600.0;
        const double v = f.exact(t);
        if (v < lowest) {
            lowest = v;
            true_min = t;
        }
    }
    INFO("expected minimum " << expected << ": rendered " << found
                             << ", the exact pattern's by the same fit " << found_exact
                             << ", its true minimum " << true_min << " (" << x.size() << " cells)");
    CHECK(x.size() >= 5);
    CHECK(std::abs(found - found_exact) < 0.01 * std::abs(expected));
    CHECK(std::abs(true_min - expected) < 0.01 * std::abs(expected));
}

// The profile over lo < |xi| < hi in bins of `bin` cells: both normalised to
// unit power there, the energy-weighted L1 difference must be below 5 %,
// over more than min_bins bins; and every lobe found an exit point.
void check_profile(const FarField& f, double lo, double hi, int bin, std::size_t min_bins) {
    std::vector<double> rendered, reference;
    for (std::size_t i = 0; i + static_cast<std::size_t>(bin) <= f.xi.size();
         i += static_cast<std::size_t>(bin)) {
        double p = 0, r = 0;
        bool in = true;
        for (std::size_t j = i; j < i + static_cast<std::size_t>(bin); ++j) {
            in = in && std::abs(f.xi[j]) > lo && std::abs(f.xi[j]) < hi;
            p += f.power[j];
            r += f.reference[j];
        }
        if (in) {
            rendered.push_back(p);
            reference.push_back(r);
        }
    }
    double rendered_sum = 0, reference_sum = 0;
    for (std::size_t i = 0; i < rendered.size(); ++i) {
        rendered_sum += rendered[i];
        reference_sum += reference[i];
    }
    double difference = 0;
    for (std::size_t i = 0; i < rendered.size(); ++i)
        difference += std::abs(rendered[i] / rendered_sum - reference[i] / reference_sum);
    INFO("profile: energy-weighted difference from the exact Fraunhofer pattern "
         << difference << " over " << rendered.size() << " bins of " << bin << " cells ("
         << f.stats.diffraction_stats.lobes << " lobes, " << f.stats.render_seconds << " s)");
    CHECK(rendered.size() > min_bins);
    CHECK(difference < 0.05);
    CHECK(f.stats.diffraction_stats.no_exit_point == 0);
}

}  // namespace

TEST_CASE("slit: far-field fringe minima at sin(theta) = m lambda / w, profile within 5 %",
          "[stat][render][diffraction]") {
    const double w = kSigma / 2;
    // 240 cells over |theta| <= 0.3 rad, 3000 rays per cell: 720 000 rays.
    const FarField f = render_far_field({{-w / 2, w / 2}}, 240, 0.3, 3000);
    for (const int m : {1, 2})
        for (const double side : {-1.0, 1.0})
            check_minimum(f, side * m * kLambda / w, 0.012);
    // Beyond the 0th order, in bins of 4 cells (0.0096 in xi, 8 bins per
    // fringe). At this many rays the noise alone is ~3 %: per cell (no
    // bins) it is 5 %.
    check_profile(f, 0.035, 0.28, 4, 40);
}

TEST_CASE("double slit: far-field minima at sin(theta) = (m + 1/2) lambda / s, profile within 5 %",
          "[stat][render][diffraction]") {
    // Slits of width sigma / 4 with centres s = sigma apart: fringes
    // lambda / s = 0.04 apart under the single slit's envelope (its first
    // zero at lambda / w = 0.16). Why not wider apart: the edge waves drop
    // the beam's gradient across a gap (the term S2.9 leaves out), a
    // relative error of about |q| / (2 sigma^2 k xi) at a slit |q| from the
    // beam point; at s = 2 sigma it shifts the fringes at xi ~ 0.03 by 10 %
    // (docs/DIFFRACTION.md), here it is 3 % at the first minimum.
    const double w = kSigma / 4, sep = kSigma;
    // 320 cells over |theta| <= 0.16 rad (40 cells per fringe), 2250 rays
    // per cell: 720 000 rays.
    const FarField f =
        render_far_field({{-sep / 2 - w / 2, -sep / 2 + w / 2}, {sep / 2 - w / 2, sep / 2 + w / 2}},
                         320, 0.16, 2250);
    // m = 1, 2 (m = 0 at 0.02 lies three times the beam's own angular width
    // 1 / (k sigma) = 0.0064 out, where the lobe's error is ~15 %).
    for (const int m : {1, 2})
        for (const double side : {-1.0, 1.0})
            check_minimum(f, side * (m + 0.5) * kLambda / sep, 0.01);  // 20 cells
    // In bins of 8 cells (0.008 in xi, 5 bins per fringe): the noise alone
    // is ~3 % in bins of 4 cells, and the lobe's own error ~3 %.
    check_profile(f, 0.04, 0.15, 8, 20);
}
