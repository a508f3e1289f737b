// Light tracing: rays from the lights, recorded by a sensor. Onto an
// irradiance plane (IrradiancePlaneDesc::light_tracing):
// rays leave the lights, scatter through the scene (shaders and
// diffraction lobes, with the same choices as the path tracer, the lobe
// built with the ray's own direction of travel d), and every crossing of
// the plane's rectangle adds the ray's power to the cell it crosses.
//
// Why: a diffraction lobe is narrow along its edge (about 1 / (k sigma)
// rad), so a path traced backwards from a cell reaches a point or
// directional light through it only when it happens to hit the edge near
// the one point the stationary-phase condition picks; a ray traced
// forwards from the light is diffracted wherever it meets an edge and
// lands where the lobe sends it. Narrow beams through slits and radio
// shadows converge this way (docs/DIFFRACTION.md).
//
// A diffracted ray restarts at its exit point, at the edge's depth, not
// at the hit: a plane closer to an obstacle than the footprint's depth
// (~R_f) can see the segment between the two twice or not at all. Keep
// planes farther than R_f from diffracting geometry.
//
// Lights only: the background radiance is not traced from. Russian
// roulette compares a ray's power with its power at the light, divided by
// the splits it came through (IntegratorSettings::light_lobe_splits: a
// camera's light paths leave a lobe in several directions; a plane's rays
// do not split).
//
// Estimator: with N rays of power P_i (W, EmissionSample), a crossing of a
// cell of area A adds P_i / (N A) in planar mode (front-side crossings,
// travelling against the normal: planar irradiance on the front,
// W m^-2) or P_i / (N A |cos theta|) in whole-sphere mode (both sides:
// scalar irradiance, W m^-2; its variance grows slowly, logarithmically,
// with grazing crossings). Rays scatter by the same step as camera
// paths (render/scatter.h) in importance transport: a refraction carries
// power, not radiance, so its weight has no 1 / eta^2.
//
// The camera's light paths (render/camera_light_paths.h) use the same ray
// loop and the same chunked reduction, with a connection to the camera at
// each vertex instead of plane crossings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "render/integrator.h"
#include "render/irradiance_plane.h"
#include "render/render_progress.h"
#include "render/scatter.h"
#include "render/scene_data.h"

namespace fsdiff {

/// The sphere directional lights shoot at: it must hold everything the
/// sensor can record (world, m).
struct LightTracingBounds {
    vec3 center{0.0f};
    float radius = 1.0f;
};

/// The sphere around the scene's geometry (what a camera can see lit).
LightTracingBounds scene_light_tracing_bounds(const detail::SceneData& scene);

/// What a sensor records of a light ray.
class LightRayObserver {
  public:
    /// Each segment: the ray (ray.o, ray.d) with throughput ray.beta (W)
    /// up to its hit at distance t_hit (m; infinite when it hits nothing).
    virtual void segment(const PathState& ray, float t_hit) = 0;
    /// The connections made at the ray's vertices (null: none).
    virtual VertexLighting* lighting() = 0;

  protected:
    ~LightRayObserver() = default;
};

/// Traces one light ray from a light chosen by power (each type's emission
/// sampling towards `bounds`), scattering it like a path in importance
/// transport, and reports it to `observer`.
void trace_light_ray(const detail::SceneData& scene, const IntegratorSettings& settings,
                     const LightTracingBounds& bounds, Rng& rng, RayCounters& counters,
                     DiffractionCounters* diffraction_counters, LightRayObserver& observer);

/// One addition a light ray makes to the sensor's sums: element `index`
/// gains `value` (the sensor's unit times the number of rays).
struct LightDeposit {
    std::size_t index = 0;
    double value = 0;
};

/// Runs `trace(rng, counters, deposits)` for light rays 0 .. rays - 1, ray i
/// with the stream Rng::for_sample(seed, i, stream), and returns the sums of
/// `size` numbers its deposits make, divided by `rays`. Rays go in chunks of
/// a fixed size, traced in parallel a batch of chunks at a time; each
/// batch's deposits are then added in chunk and ray order, so the result is
/// bit-identical for any thread count and memory does not grow with `size`
/// times the threads (a camera's 3 numbers per pixel). Call inside the task
/// arena that bounds the threads. progress.stop_requested() is polled
/// before every chunk (true: return early, the result incomplete); each
/// finished chunk is reported to progress.finished() (its samples are light
/// rays).
using LightRayTrace = std::function<void(Rng&, WorkCounters&, std::vector<LightDeposit>&)>;
std::vector<double> reduce_light_rays(std::uint64_t seed, std::uint64_t stream, std::uint64_t rays,
                                      std::size_t size, RenderProgress& progress,
                                      const LightRayTrace& trace);

/// Traces `rays` light rays onto `plane` and returns each cell's estimate
/// (row-major, columns x rows, W m^-2), by reduce_light_rays (stream 0).
std::vector<double> trace_light_rays(const detail::SceneData& scene,
                                     const IntegratorSettings& settings,
                                     const IrradiancePlane& plane, std::uint64_t seed,
                                     std::uint64_t rays, RenderProgress& progress);

}  // namespace fsdiff
