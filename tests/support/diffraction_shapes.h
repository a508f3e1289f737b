// Obstacles for diffraction tests, as FootprintTriangles.
#pragma once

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

}  // namespace fsdiff::test
