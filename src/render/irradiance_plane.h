// The irradiance-plane sensor ("radio map", fsdiff/scene.h
// IrradiancePlaneDesc): each cell estimates the power per unit area
// arriving at a point drawn uniformly in the cell.
//
// Estimator, per sample: next-event estimation at the cell point (the
// lights seen directly, delta lights included), plus one direction drawn
// at the point and traced with the path tracer, the two combined with the
// power heuristic. Whole-sphere mode (scalar irradiance, W m^-2):
// E0 = int_S2 L(w) dw, directions uniform on the sphere (density 1 / 4 pi).
// Hemisphere mode (planar irradiance, W m^-2): E = int_H+ L(w) cos(theta) dw
// on the +normal side, directions cosine-distributed (density cos / pi).
//
// The plane is not geometry: it casts no shadow and is invisible to
// cameras; cells inside a closed object see its inside (normally 0).
// Frame: right = normalize(up x normal) is the image's +x, up its -y (row 0
// on the +up edge); sizes in metres, world coordinates.
#pragma once

#include "core/pixel_positions.h"
#include "core/rng.h"
#include "fsdiff/scene.h"
#include "render/integrator.h"
#include "render/scene_data.h"

namespace fsdiff {

class IrradiancePlane {
  public:
    explicit IrradiancePlane(const IrradiancePlaneDesc& desc);

    int columns() const { return cells_.x; }
    int rows() const { return cells_.y; }
    /// World point at raster position r (r.x in [0, columns), r.y in [0, rows)).
    vec3 point(vec2 r) const;
    /// One sample of the irradiance (W m^-2, per channel) at the pixel
    /// sample's raster position (its connection numbers draw the cell's
    /// edge connection).
    Spectrum sample(const detail::SceneData& scene, const IntegratorSettings& settings,
                    const PixelSample& sample, Rng& rng, RayCounters& counters,
                    DiffractionCounters* dc) const;
    /// Where the segment o + t d, 0 < t < t_max, crosses the rectangle:
    /// the cell index (row-major) and the estimator's factor 1 / A (planar
    /// mode, front-side crossings only) or 1 / (A |cos|) (whole sphere);
    /// false if it does not cross (or crosses from behind in planar mode).
    bool crossing(const vec3& o, const vec3& d, float t_max, std::size_t& cell,
                  double& factor) const;
    bool light_tracing() const { return light_tracing_; }

  private:
    glm::dvec3 center_, normal_, up_, right_;
    glm::dvec2 size_;
    glm::ivec2 cells_;
    bool hemisphere_, light_tracing_;
};

}  // namespace fsdiff
