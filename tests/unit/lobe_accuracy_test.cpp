// The closed-form lobe (sum of masked edge waves) against the exact
// Fraunhofer integral of the Gaussian beam over the obstacle
// (tests/support/fraunhofer_reference.h, closed form for rectangles), at
// sigma = 25 lambda: energy-weighted relative error outside the central peak.
#include <catch2/catch.hpp>

#include "diffraction/aperture.h"
#include "tests/support/fraunhofer_reference.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9, kSigma = 25 * kLambda;

struct Rect {
    const char* name;
    double x0, x1, y0, y1;  // in sigma
};

// sum |I_lobe - I_exact| / sum I_exact over xi in [-0.3, 0.3]^2, |xi| > 0.05
// (outside the central peak, whose half width is ~1 / (k sigma) = 0.006).
double lobe_error(const Rect& r, double max_edge_over_sigma, std::size_t* edges = nullptr) {
    const double x0 = r.x0 * kSigma, x1 = r.x1 * kSigma, y0 = r.y0 * kSigma, y1 = r.y1 * kSigma;
    const glm::dvec3 a(x0, y0, 0), b(x1, y0, 0), c(x1, y1, 0), d(x0, y1, 0), n(0, 0, -1);
    // Facing the beam (+z): clockwise seen from +z; the diagonal a-c is shared.
    const std::vector<FootprintTriangle> tris = {{{a, d, c}, {std::nullopt, std::nullopt, n}},
                                                 {{a, c, b}, {n, std::nullopt, std::nullopt}}};
    Beam beam;
    beam.d = glm::dvec3(0, 0, 1);
    beam.wavelength_m = kLambda;
    beam.sigma_m = kSigma;
    ApertureSettings settings;
    settings.max_edge_over_sigma = max_edge_over_sigma;
    const Aperture ap = build_aperture(tris, beam, settings);
    if (edges)
        *edges = ap.edges.size();
    double diff = 0, total = 0;
    const int n_grid = 200;
    for (int i = 0; i < n_grid; ++i)
        for (int j = 0; j < n_grid; ++j) {
            const glm::dvec2 xi(-0.3 + (i + 0.5) * 0.6 / n_grid, -0.3 + (j + 0.5) * 0.6 / n_grid);
            if (glm::length(xi) < 0.05)
                continue;
            // The reference takes xi in the world x, y axes; the lobe in its (t, b) frame.
            const glm::dvec2 xi_world = xi.x * glm::dvec2(ap.t) + xi.y * glm::dvec2(ap.b);
            const double exact =
                std::norm(test::psi_rectangle(x0, x1, y0, y1, 0.0, ap.k, kSigma, xi_world));
            diff += std::abs(std::norm(lobe_field(ap, xi)) - exact);
            total += exact;
        }
    return diff / total;
}

}  // namespace

TEST_CASE("lobe vs exact Fraunhofer integral: rectangles at sigma = 25 lambda", "[diffraction]") {
    const Rect rects[] = {{"square plate 1.4 x 1.4 sigma, centred", -0.7, 0.7, -0.7, 0.7},
                          {"rectangle 1.4 x 1.3 sigma, offset", 0.3, 1.7, -0.6, 0.7}};
    for (const Rect& r : rects) {
        SECTION(r.name) {
            // The table in docs/DIFFRACTION.md; the error shrinks with subdivision
            // towards the term S2.9 drops (~3-4 %).
            double previous = 1.0;
            for (double max_edge : {4.0, 1.0, 0.5, 0.25}) {
                std::size_t edges = 0;
                const double e = lobe_error(r, max_edge, &edges);
                INFO("edges <= " << max_edge << " sigma: " << edges << " edges, error " << 100 * e
                                 << " %");
                CHECK(e < previous);
                previous = e;
                if (max_edge <= 0.5)
                    CHECK(e <= 0.05);
            }
        }
    }
}
