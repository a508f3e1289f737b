// Reciprocity of the lobe (docs/ALGORITHM.md section 6: the asymmetry is
// measured on simple cases and reported). A path tracer builds the lobe with d =
// the direction its own ray arrives in, a light tracer with the light's: for
// the two to agree, the lobe per unit solid angle from w_i into w_o,
// g_w(w_o | d = w_i) = g_xi cos(theta_o), must equal g_w(-w_i | d = -w_o).
// It is not exact (the aperture is the obstacle projected along d), so the
// test bounds the asymmetry where it is small and reports it where it is
// not (docs/DIFFRACTION.md, "Reciprocity").
#include <catch2/catch.hpp>

#include <cmath>

#include "diffraction/lobe.h"
#include "tests/support/diffraction_shapes.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9;
constexpr double kSigma = 25 * kLambda;

// g_w(w_o) of the lobe at the origin for a beam along d.
double lobe_per_solid_angle(const std::vector<FootprintTriangle>& obstacle, glm::dvec3 d,
                            glm::dvec3 wo) {
    Beam beam;
    beam.d = d;
    beam.wavelength_m = kLambda;
    beam.sigma_m = kSigma;
    const Lobe lobe(build_aperture(obstacle, beam));
    return lobe.eval(lobe.to_xi(wo)) * glm::dot(wo, lobe.aperture().d);
}

// A thin plate x <= edge (both faces, so a beam from either side has a front
// face), the beam point on it.
std::vector<FootprintTriangle> two_sided_plate(double edge) {
    std::vector<FootprintTriangle> plate =
        test::facing_rectangle(-20 * kSigma, edge, -20 * kSigma, 20 * kSigma);
    const std::size_t n = plate.size();
    for (std::size_t i = 0; i < n; ++i) {
        FootprintTriangle back = plate[i];
        std::swap(back.v[1], back.v[2]);  // edge 0 <-> 2 swap places, reversed
        std::swap(back.neighbour_normal[0], back.neighbour_normal[2]);
        for (auto& nn : back.neighbour_normal)
            if (nn)
                nn = -*nn;
        plate.push_back(back);
    }
    return plate;
}

}  // namespace

TEST_CASE("lobe reciprocity: g(w_o | w_i) against g(-w_i | -w_o) behind a straight edge",
          "[diffraction]") {
    for (const double edge : {0.5 * kSigma, 1.5 * kSigma}) {
        const auto plate = two_sided_plate(edge);
        for (const double incidence : {0.0, 0.3}) {
            const glm::dvec3 wi(std::sin(incidence), 0, std::cos(incidence));
            for (const double deflection : {-0.3, -0.1, -0.03, 0.03, 0.1, 0.3, 0.6}) {
                const double theta = incidence + deflection;
                // Slightly out of the plane of incidence, off the edge's axis of symmetry.
                const glm::dvec3 wo =
                    glm::normalize(glm::dvec3(std::sin(theta), 0.002, std::cos(theta)));
                const double forward = lobe_per_solid_angle(plate, wi, wo);
                const double reverse = lobe_per_solid_angle(plate, -wo, -wi);
                REQUIRE(forward > 0);
                REQUIRE(reverse > 0);
                const double db = 10 * std::log10(forward / reverse);
                INFO("edge " << edge / kSigma << " sigma from the beam point, incidence "
                             << incidence << " rad, deflection " << deflection << " rad: " << db
                             << " dB");
                // Paraxially the two projections agree. Measured: within
                // 0.24 dB up to 0.1 rad, 1.0 dB at 0.3 rad, 3.0 dB at 0.6 rad
                // (oblique incidence, the edge near the beam point).
                if (std::abs(deflection) <= 0.1)
                    CHECK(std::abs(db) < 0.35);
                else if (std::abs(deflection) <= 0.3)
                    CHECK(std::abs(db) < 1.2);
                else
                    WARN("reciprocity at a 0.6 rad deflection: "
                         << db << " dB (edge " << edge / kSigma << " sigma, incidence " << incidence
                         << " rad)");
            }
        }
    }
}
