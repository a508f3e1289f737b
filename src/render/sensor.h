// Sensors: what a render measures, one estimate per pixel sample (pbrt's
// EvaluatePixelSample; the path itself is render/integrator.h's Li). A
// camera measures radiance (W m^-2 sr^-1, channels R, G, B); an irradiance
// plane the power per unit area arriving at each cell (W m^-2, channel E),
// either from paths started at the cells or, for a plane marked
// light_tracing, by rays from the lights (render/light_tracer.h).
//
// A new sensor: a class here (or in its own file beside it) and one branch
// in make_sensor(); the scheduler (render/tile_scheduler.h), the film and
// the integrator do not change.
//
// Raster coordinates: (0, 0) is the top-left corner of the image, x to the
// right, y down, one unit per pixel or cell.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/math.h"
#include "core/pixel_positions.h"
#include "core/rng.h"
#include "fsdiff/render.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "render/irradiance_plane.h"
#include "render/scene_data.h"

namespace fsdiff {

struct DiffractionCounters;

class Sensor {
  public:
    virtual ~Sensor() = default;
    int width() const { return width_; }
    int height() const { return height_; }
    /// The film's channels: {"R", "G", "B"} or {"E"}.
    virtual std::vector<std::string> channels() const = 0;
    /// One estimate of pixel sample `sample` (its raster position and its
    /// edge connection's numbers) with the sample's own random stream, per
    /// channel, in the sensor's unit.
    virtual Spectrum estimate(const detail::SceneData& scene, const IntegratorSettings& settings,
                              const PixelSample& sample, Rng& rng, RayCounters& counters,
                              DiffractionCounters* dc) const = 0;
    /// Non-null when the sensor is measured by light tracing onto this
    /// plane instead of per pixel sample.
    virtual const IrradiancePlane* light_traced_plane() const { return nullptr; }
    /// Non-null for a camera (its light paths connect to it).
    virtual const Camera* camera() const { return nullptr; }
    /// EXR metadata: its kind and name ("fsdiff:camera", "front"), and its
    /// unit ("radiance W m^-2 sr^-1").
    virtual std::pair<std::string, std::string> kind_and_name() const = 0;
    virtual std::string unit() const = 0;

  protected:
    Sensor(int width, int height) : width_(width), height_(height) {}

  private:
    int width_, height_;
};

/// The image width of a camera when neither the caller nor the scene gives one.
constexpr int kDefaultImageWidth = 640;
/// The height (rounded, not yet checked against the limits) that keeps the
/// camera's own aspect ratio at `width`: used when no height is given.
double height_at_camera_aspect(const CameraDesc& camera, int width);

/// Which sensor a render measures and at what size, chosen from the
/// settings and the scene (not yet checked against the limits of
/// fsdiff/render.h). Throws fsdiff::Error (Usage) for an unknown camera or
/// plane, --resolution with a plane, or a camera aspect that gives no height.
struct SensorChoice {
    SensorChoice() = default;
    SensorChoice(const SensorChoice&) = delete;  // camera may point at fallback
    SensorChoice& operator=(const SensorChoice&) = delete;
    const CameraDesc* camera = nullptr;  ///< exactly one of camera and plane
    const IrradiancePlaneDesc* plane = nullptr;
    CameraDesc fallback;  ///< the default camera, when the scene has none
    int width = 0, height = 0;
};
void choose_sensor(const detail::SceneData& scene, const RenderSettings& settings,
                   SensorChoice& choice);

/// The sensor of a choice whose size has been checked.
std::unique_ptr<Sensor> make_sensor(const SensorChoice& choice);

}  // namespace fsdiff
