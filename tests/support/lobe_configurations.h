// Lobes shared by the unit and statistical tests of src/diffraction/lobe.h.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "diffraction/lobe.h"
#include "tests/support/diffraction_shapes.h"

namespace fsdiff::test {

using diffraction::Aperture;
using diffraction::ApertureSettings;
using diffraction::Beam;
using diffraction::build_aperture;
using diffraction::cdouble;
using diffraction::EdgePiece;
using diffraction::Lobe;

// An aperture made of hand-written edge pieces (power 1 stands in for P_A).
inline diffraction::Aperture hand_aperture(std::vector<EdgePiece> edges, double k) {
    Aperture ap;
    ap.k = k;
    // A beam wide enough that no edge is longer than the 4 sigma the
    // proposal caps its length at (lobe.cpp): these edges are not cut from
    // a footprint, and the proposal follows their own lengths.
    ap.sigma = 1.0;
    for (const EdgePiece& e : edges)
        ap.sigma = std::max(ap.sigma, std::max(e.mask_length, glm::length(e.e)));
    ap.footprint_radius = 3.0;
    ap.power = 1.0;
    ap.edges = std::move(edges);
    return ap;
}

inline diffraction::EdgePiece edge_piece(glm::dvec2 v, glm::dvec2 e, cdouble a, cdouble b) {
    EdgePiece p;
    p.v = v;
    p.e = e;
    p.a = a;
    p.b = b;
    p.mask_length = glm::length(e);
    return p;
}

inline diffraction::Beam lobe_test_beam(double sigma_wavelengths) {
    Beam b;
    b.d = glm::dvec3(0, 0, 1);
    b.wavelength_m = 500e-9;
    b.sigma_m = sigma_wavelengths * b.wavelength_m;
    return b;
}

// The configurations of the sampling tests: one edge, two edges, a
// triangle and a plate tilted by 60 degrees at sigma = 5 lambda (many
// edges), all with a != b.
inline std::vector<std::pair<const char*, diffraction::Lobe>> lobe_configurations() {
    std::vector<std::pair<const char*, Lobe>> out;
    const double k = 1.0;  // lengths below are in units of 1/k
    out.emplace_back(
        "one edge",
        Lobe(hand_aperture({edge_piece({0.3, -0.2}, {12.0, 5.0}, {1.0, 0.2}, {0.2, -0.4})}, k)));
    out.emplace_back(
        "two edges",
        Lobe(hand_aperture({edge_piece({0.0, 0.0}, {0.0, 20.0}, {0.8, 0.0}, {0.1, 0.3}),
                            edge_piece({5.0, 1.0}, {-6.0, -4.0}, {0.05, 0.0}, {0.9, 0.0})},
                           k)));
    const double s = 5 * 500e-9;
    const glm::dvec3 a(-0.6 * s, -0.5 * s, 0), b(0.9 * s, -0.2 * s, 0), c(0.1 * s, 0.8 * s, 0);
    out.emplace_back(
        "triangle (many edges)",
        Lobe(build_aperture({{{a, c, b}, {}}}, lobe_test_beam(5.0), ApertureSettings{})));
    // The plate: the rectangle [0.3, 1.7] x [-0.6, 0.7] sigma rotated about x
    // so that y -> (y, y tan 60) (its projection is the rectangle).
    auto plate = facing_rectangle(0.3 * s, 1.7 * s, -0.6 * s, 0.7 * s);
    tilt_by_slope(plate, std::tan(3.14159265358979323846 / 3));
    out.emplace_back("plate tilted by 60 degrees",
                     Lobe(build_aperture(plate, lobe_test_beam(5.0), ApertureSettings{})));
    return out;
}

}  // namespace fsdiff::test
