// The far field of a slit, rendered by light tracing onto an irradiance
// plane: a narrow beam (a spot light 100 m away) through a slit of width
// w = sigma / 2 in an opaque screen, the plane 200 m behind it (1.3e3 w^2 /
// lambda: the far field). The rendered fringe minima must lie within 1 %
// of sin(theta) = m lambda / w of those of the exact Fraunhofer pattern of
// the Gaussian beam (averaged over where the beam's rays hit the screen),
// whose minima lie within 1 % of m lambda / w, and the profile must lie
// within 5 % (energy-weighted) of that pattern (docs/DIFFRACTION.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "fsdiff/render.h"
#include "render/light.h"
#include "tests/support/fraunhofer_reference.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

namespace {

constexpr double kLambda = 1e-3;         // m
constexpr double kSigma = 25 * kLambda;  // m
constexpr double kWidth = 0.5 * kSigma;  // slit, m
constexpr double kDistance = 200;        // screen to plane, m
constexpr double kBeamRadius = 0.11;     // where the spot's rays meet the screen, m
constexpr double kMaxAngle = 0.3;        // rad, half the plane's width
constexpr int kCells = 240;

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

}  // namespace

TEST_CASE("slit: far-field fringe minima at sin(theta) = m lambda / w, profile within 5 %",
          "[stat][render][diffraction]") {
    test::SceneBuilder b;
    const int screen = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(screen);
    b.data().materials[static_cast<std::size_t>(screen)].reflectance_hint = 0.0f;
    // Two slabs, cut finer near the slit so that a footprint holds small
    // triangles (lobe construction time grows with the faces inside it).
    std::vector<float> xl = {-0.3f, -0.2f, -0.15f, -0.1f, -0.05f, static_cast<float>(-kWidth / 2)};
    std::vector<float> xr;
    for (auto it = xl.rbegin(); it != xl.rend(); ++it)
        xr.push_back(-*it);
    std::vector<float> ys;
    for (int i = 0; i <= 12; ++i)
        ys.push_back(-0.3f + 0.05f * static_cast<float>(i));
    b.slab_solid(xl, ys, -1e-4f, 0, screen);
    b.slab_solid(xr, ys, -1e-4f, 0, screen);
    const float cone = static_cast<float>(std::atan(kBeamRadius / 100.0));
    b.data().lights.push_back(
        make_spot_light(vec3(0, 0, -100), vec3(0, 0, 1), Spectrum(1.0f), cone, cone));
    const double half_width = kDistance * std::tan(kMaxAngle);
    // 12 m along the slit: the whole beam in that direction.
    IrradiancePlaneDesc& plane = b.irradiance_plane("far", {0, 0, kDistance}, {0, 0, -1}, {0, 1, 0},
                                                    {2 * half_width, 12}, {kCells, 1});
    plane.hemisphere = true;
    plane.light_tracing = true;
    b.data().defaults.diffraction.wavelength_m = kLambda;
    // The settings at which the lobe is within 5 % of the exact integral
    // for a slit (docs/DIFFRACTION.md): R_f = 4 sigma, edges <= sigma / 2.
    b.data().defaults.diffraction.footprint_sigmas = 4;
    b.data().defaults.diffraction.max_edge_over_sigma = 0.5;
    const auto scene = b.build();
    RenderSettings s;
    s.irradiance_plane = "far";
    s.spp = 3000;  // 720 000 rays: see the profile check below
    s.max_depth = 1;
    RenderStats stats;
    const Image img = render(*scene, s, &stats);

    // Power per cell and its direction cosine range.
    std::vector<double> xi(kCells), power(kCells), reference(kCells);
    const double k = 2 * M_PI / kLambda;
    // The exact Fraunhofer pattern (along the slit's normal, integrated
    // along it) of the beam hitting the screen at p_x, normalised by the
    // power the screen intercepts, averaged over the beam's uniform disc.
    const auto exact = [&](double x) {
        double sum = 0, weights = 0;
        const int n = 200;
        for (int i = 0; i < n; ++i) {
            const double px = -kBeamRadius + (i + 0.5) * 2 * kBeamRadius / n;
            if (std::abs(px) < kWidth / 2)
                continue;  // through the slit: not diffracted
            const double rho = std::sqrt(kBeamRadius * kBeamRadius - px * px);
            const auto psi =
                test::psi_rectangle(-0.3 - px, -kWidth / 2 - px, -1, 1, 0, k, kSigma, {x, 0}) +
                test::psi_rectangle(kWidth / 2 - px, 0.3 - px, -1, 1, 0, k, kSigma, {x, 0});
            const double a = (-kWidth / 2 - px) / (std::sqrt(2.0) * kSigma);
            const double c = (kWidth / 2 - px) / (std::sqrt(2.0) * kSigma);
            const double intercepted =
                std::sqrt(2 * M_PI) * kSigma * (1 - 0.5 * (std::erf(c) - std::erf(a)));
            sum += rho * std::norm(psi) / intercepted;
            weights += rho;
        }
        return sum / weights;
    };
    for (int i = 0; i < kCells; ++i) {
        const double x0 = -half_width + 2 * half_width * i / kCells;
        const double x1 = x0 + 2 * half_width / kCells;
        const double xi0 = x0 / std::hypot(x0, kDistance), xi1 = x1 / std::hypot(x1, kDistance);
        xi[static_cast<std::size_t>(i)] = 0.5 * (xi0 + xi1);
        power[static_cast<std::size_t>(i)] = static_cast<double>(img.at(i, 0, 0)) * (x1 - x0) * 12;
        double r = 0;
        for (int q = 0; q < 4; ++q)
            r += exact(xi0 + (q + 0.5) * (xi1 - xi0) / 4) * (xi1 - xi0) / 4;
        reference[static_cast<std::size_t>(i)] = r;
    }

    // Minima: a parabola fitted to the cells within +-0.012 of m lambda / w.
    for (const int m : {1, 2}) {
        for (const double side : {-1.0, 1.0}) {
            const double expected = side * m * kLambda / kWidth;
            std::vector<double> x, y, yr;
            for (int i = 0; i < kCells; ++i)
                if (std::abs(xi[static_cast<std::size_t>(i)] - expected) < 0.012) {
                    x.push_back(xi[static_cast<std::size_t>(i)]);
                    y.push_back(power[static_cast<std::size_t>(i)]);
                    yr.push_back(reference[static_cast<std::size_t>(i)]);
                }
            // The fit is biased by the pattern's asymmetry about a minimum, so
            // the rendered minimum is compared with the same fit of the exact
            // pattern, and the exact pattern's own minimum (on a fine grid)
            // with m lambda / w.
            const double found = parabola_vertex(x, y), found_exact = parabola_vertex(x, yr);
            double true_min = expected, lowest = 1e300;
            for (int j = -600; j <= 600; ++j) {
                const double t = expected + 0.012 * j / 600.0;
                if (exact(t) < lowest) {
                    lowest = exact(t);
                    true_min = t;
                }
            }
            INFO("m = " << m << (side < 0 ? " (left)" : " (right)") << ": rendered minimum "
                        << found << ", the exact pattern's by the same fit " << found_exact
                        << ", its true minimum " << true_min << ", m lambda / w " << expected);
            CHECK(std::abs(found - found_exact) < 0.01 * std::abs(expected));
            CHECK(std::abs(true_min - expected) < 0.01 * std::abs(expected));
        }
    }

    // The profile beyond the 0th order (|xi| in [0.035, 0.28]), in bins of
    // 4 cells (0.0096 in xi, 8 bins per fringe): both normalised to unit
    // power there, the energy-weighted L1 difference. At this many rays the
    // noise alone is ~3 %: per cell (no bins) it is 5 %.
    std::vector<double> rendered_bins, reference_bins;
    for (int i = 0; i + 4 <= kCells; i += 4) {
        double p = 0, r = 0;
        bool in = true;
        for (int j = i; j < i + 4; ++j) {
            const double x = std::abs(xi[static_cast<std::size_t>(j)]);
            in = in && x > 0.035 && x < 0.28;
            p += power[static_cast<std::size_t>(j)];
            r += reference[static_cast<std::size_t>(j)];
        }
        if (in) {
            rendered_bins.push_back(p);
            reference_bins.push_back(r);
        }
    }
    double rendered_sum = 0, reference_sum = 0;
    for (std::size_t i = 0; i < rendered_bins.size(); ++i) {
        rendered_sum += rendered_bins[i];
        reference_sum += reference_bins[i];
    }
    double difference = 0;
    for (std::size_t i = 0; i < rendered_bins.size(); ++i)
        difference += std::abs(rendered_bins[i] / rendered_sum - reference_bins[i] / reference_sum);
    INFO("slit profile: energy-weighted difference from the exact Fraunhofer pattern "
         << difference << " over " << rendered_bins.size() << " bins ("
         << stats.diffraction_stats.lobes << " lobes, " << stats.render_seconds << " s)");
    CHECK(rendered_bins.size() > 40);
    CHECK(difference < 0.05);
    CHECK(stats.diffraction_stats.no_exit_point == 0);
}
