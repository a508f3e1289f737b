// A camera pixel's edge connections at its paths' first vertex
// (--connections with a camera; docs/ALGORITHM.md section 6b).
//
// Prepared once per pixel (render/sensor.cpp caches them per thread) at
// the first hits of 17 probe rays through the pixel: its centre, then the
// centres of a 4 x 4 grid of its sixteenths. A probe whose hit lies on the
// plane of an earlier probe's hit shares that probe's connections, so a
// pixel that sees one surface prepares once, at its centre. A pixel
// straddling a silhouette (a roof's edge with the ground beyond it)
// prepares for each surface it sees: the connections of a roof point serve
// the ground behind it badly or not at all (their edges are not the ground
// point's).
//
// A sample's first hit at p takes the connections of the probe on p's
// plane, else of the probe nearest p. The choice depends on the pixel and
// p only, so sample() and pdf() at that vertex use one density, and the
// image is the same for any thread count. A probe that misses the scene or
// meets a delta shader has no connections (nor do the samples that take
// it).
//
// Units: metres; raster positions in pixels.
#pragma once

#include <array>
#include <cstdint>

#include "core/math.h"
#include "render/camera.h"
#include "render/edge_connection.h"
#include "render/integrator.h"
#include "render/scene_data.h"

namespace fsdiff {

class PixelConnections {
  public:
    /// Traces the probe rays of pixel `pixel` of `camera` and prepares the
    /// connections of each distinct surface they meet (with pairs at
    /// connection order 2), counting the rays in `counters`.
    void prepare(const detail::SceneData& scene, const IntegratorSettings& settings,
                 const Camera& camera, glm::ivec2 pixel, RayCounters& counters);
    /// Whether some probe has connections.
    bool usable() const;
    /// The connections for a first hit at p (world, m) whose geometric
    /// normal is ng (unit), or null.
    EdgeConnection* at(const vec3& p, const vec3& ng);

  private:
    static constexpr int kGrid = 4;  ///< probes per side of the grid
    static constexpr int kProbes = 1 + kGrid * kGrid;
    struct Probe {
        vec3 p{0.0f}, ng{0.0f, 0.0f, 1.0f};
        bool hit = false;
        int connection = -1;  ///< index into connections_, or -1: none
    };
    std::array<Probe, kProbes> probes_;
    std::array<EdgeConnection, kProbes> connections_;
};

}  // namespace fsdiff
