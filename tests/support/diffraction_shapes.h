// Obstacles for diffraction tests, as FootprintTriangles.
#pragma once

#include <optional>
#include <vector>

#include "diffraction/aperture.h"

namespace fsdiff::test {

/// The rectangle [x0, x1] x [y0, y1] (m) in the plane z = offset.z, shifted
/// by offset, facing a beam along +z (normal -z: clockwise seen from +z), as
/// two triangles whose shared diagonal a-c is interior.
inline std::vector<diffraction::FootprintTriangle> facing_rectangle(
    double x0, double x1, double y0, double y1, const glm::dvec3& offset = glm::dvec3(0.0)) {
    const glm::dvec3 a = offset + glm::dvec3(x0, y0, 0), b = offset + glm::dvec3(x1, y0, 0),
                     c = offset + glm::dvec3(x1, y1, 0), d = offset + glm::dvec3(x0, y1, 0);
    const glm::dvec3 n(0, 0, -1);
    return {{{a, d, c}, {std::nullopt, std::nullopt, n}},   // edge c -> a is the diagonal
            {{a, c, b}, {n, std::nullopt, std::nullopt}}};  // edge a -> c is the diagonal
}

/// An L-shaped plate (a concave corner at the origin): [-s, 0] x [-s, s] and
/// [0, s] x [-s, 0] (m), facing a beam along +z.
inline std::vector<diffraction::FootprintTriangle> l_shaped_plate(double s) {
    std::vector<diffraction::FootprintTriangle> plate = facing_rectangle(-s, 0.0, -s, s);
    const auto arm = facing_rectangle(0.0, s, -s, 0.0);
    plate.insert(plate.end(), arm.begin(), arm.end());
    return plate;
}

// An n x n grid over [x0, x1] x [y0, y1] at z = 0, facing a beam along +z,
// as 2 n^2 triangles with their neighbours' normals (quad (i, j) is the
// triangles (a, d, c) and (a, c, b), as facing_rectangle).
inline std::vector<diffraction::FootprintTriangle> facing_grid(int n, double x0, double x1,
                                                               double y0, double y1) {
    const glm::dvec3 normal(0, 0, -1);
    auto at = [&](int i, int j) {
        return glm::dvec3(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n, 0.0);
    };
    auto across = [&](bool inside) {
        return inside ? std::optional<glm::dvec3>(normal) : std::nullopt;
    };
    std::vector<diffraction::FootprintTriangle> out;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const glm::dvec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            // Edges a->d (left), d->c (top), c->a (diagonal); a->c, c->b (right), b->a (bottom).
            out.push_back({{a, d, c}, {across(i > 0), across(j + 1 < n), normal}});
            out.push_back({{a, c, b}, {normal, across(i + 1 < n), across(j > 0)}});
        }
    return out;
}

/// Tilts a flat plate (z = const, neighbours within the plate) into the plane
/// z = g y: the projection along z is unchanged, the depth gradient is (0, g).
inline void tilt_by_slope(std::vector<diffraction::FootprintTriangle>& plate, double g) {
    for (auto& t : plate) {
        for (auto& v : t.v)
            v.z = g * v.y;
        for (auto& n : t.neighbour_normal)
            if (n)
                n = glm::cross(t.v[1] - t.v[0], t.v[2] - t.v[0]);  // the same plane
    }
}

}  // namespace fsdiff::test
