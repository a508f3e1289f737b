// One triangle of a diffraction footprint: the neutral type between the
// layer that gathers the obstacle (geometry/footprint_query.h, through the
// BVH) and the one that turns it into a lobe (diffraction/aperture.h),
// so that neither includes the other.
#pragma once

#include <array>
#include <optional>

#include "core/math.h"

namespace fsdiff {

/// A triangle with what the silhouette test needs to know about its three
/// neighbours. Edge i runs from v[i] to v[(i + 1) % 3].
struct FootprintTriangle {
    std::array<glm::dvec3, 3> v;  ///< world positions, m; CCW = front (normal (v1-v0) x (v2-v0))
    /// Geometric normal (any length) of the face across edge i; empty for a
    /// boundary edge. Non-manifold edges (three or more faces) are passed
    /// as boundary edges: each face then diffracts on its own (docs/DIFFRACTION.md).
    std::array<std::optional<glm::dvec3>, 3> neighbour_normal;
};

}  // namespace fsdiff
