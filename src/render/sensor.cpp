#include "render/sensor.h"

#include <cmath>

#include "fsdiff/error.h"
#include "render/edge_connection.h"
#include "render/interaction.h"
#include "render/pixel_connections.h"

namespace fsdiff {

namespace {

// A camera's edge connections (--connections with a camera): prepared for
// each pixel on its first sample (render/pixel_connections.h) and reused
// for the pixel's next samples on that thread; deterministic per pixel for
// any thread count.
struct PixelConnectionCache {
    std::uint64_t render_id = 0;
    const Camera* camera = nullptr;
    glm::ivec2 pixel{-1};
    bool usable = false;
    PixelConnections connections;
};

PixelConnections* connections_for(const detail::SceneData& scene,
                                  const IntegratorSettings& settings, const Camera& camera,
                                  vec2 raster, RayCounters& counters) {
    if (!connections_enabled(scene, settings))  // (render() refuses them with light paths)
        return nullptr;
    thread_local PixelConnectionCache cache;
    const glm::ivec2 pixel(static_cast<int>(std::floor(raster.x)),
                           static_cast<int>(std::floor(raster.y)));
    if (cache.render_id != settings.render_id || cache.camera != &camera || cache.pixel != pixel) {
        cache.render_id = settings.render_id;
        cache.camera = &camera;
        cache.pixel = pixel;
        cache.connections.prepare(scene, settings, camera, pixel, counters);
        cache.usable = cache.connections.usable();
    }
    return cache.usable ? &cache.connections : nullptr;
}

class CameraSensor final : public Sensor {
  public:
    CameraSensor(const CameraDesc& desc, int width, int height)
        : Sensor(width, height), name_(desc.name), camera_(desc, width, height) {}

    std::vector<std::string> channels() const override { return {"R", "G", "B"}; }

    Spectrum estimate(const detail::SceneData& scene, const IntegratorSettings& settings,
                      const PixelSample& sample, Rng& rng, RayCounters& counters,
                      DiffractionCounters* dc) const override {
        PathStart start;
        Spectrum connected(0.0f);
        start.first_vertex = connections_for(scene, settings, camera_, sample.raster, counters);
        start.first_vertex_numbers = &sample;
        start.first_vertex_part = &connected;
        start.first_lobe_splits = settings.camera_lobe_splits;
        start.first_lobe_lit_points = settings.camera_lobe_lit_points;
        const CameraRay ray = camera_.generate(sample.raster);
        const Spectrum l = trace_path(scene, settings, ray.o, ray.d, rng, counters, dc, start);
        add_finite_mean(counters.carried_paths, l - connected);
        add_finite_mean(counters.carried_connections, connected);
        return l;
    }

    const Camera* camera() const override { return &camera_; }

    std::pair<std::string, std::string> kind_and_name() const override {
        return {"fsdiff:camera", name_};
    }
    std::string unit() const override { return "radiance W m^-2 sr^-1"; }

  private:
    std::string name_;
    Camera camera_;
};

class IrradiancePlaneSensor final : public Sensor {
  public:
    explicit IrradiancePlaneSensor(const IrradiancePlaneDesc& desc)
        : Sensor(desc.cells[0], desc.cells[1]),
          name_(desc.name),
          hemisphere_(desc.hemisphere),
          plane_(desc) {}

    std::vector<std::string> channels() const override { return {"E"}; }

    Spectrum estimate(const detail::SceneData& scene, const IntegratorSettings& settings,
                      const PixelSample& sample, Rng& rng, RayCounters& counters,
                      DiffractionCounters* dc) const override {
        return plane_.sample(scene, settings, sample, rng, counters, dc);
    }

    const IrradiancePlane* light_traced_plane() const override {
        return plane_.light_tracing() ? &plane_ : nullptr;
    }

    std::pair<std::string, std::string> kind_and_name() const override {
        return {"fsdiff:irradiance_plane", name_};
    }
    std::string unit() const override {
        return hemisphere_ ? "planar irradiance W m^-2" : "scalar irradiance W m^-2";
    }

  private:
    std::string name_;
    bool hemisphere_;
    IrradiancePlane plane_;
};

template <typename Desc>
std::string names_of(const std::vector<Desc>& items) {
    std::string known;
    for (const auto& item : items)
        known += (known.empty() ? "" : ", ") + item.name;
    return known.empty() ? "none" : known;
}

const IrradiancePlaneDesc& find_plane(const detail::SceneData& scene, const std::string& name) {
    for (const auto& p : scene.irradiance_planes)
        if (p.name == name)
            return p;
    throw Error(Error::Kind::Usage, "--irradiance-plane: no irradiance plane named '" + name +
                                        "' (the scene has: " + names_of(scene.irradiance_planes) +
                                        ")");
}

const CameraDesc& find_camera(const detail::SceneData& scene, const std::string& name,
                              CameraDesc& fallback) {
    if (name.empty()) {
        if (!scene.cameras.empty())
            return scene.cameras.front();
        fallback = detail::default_camera(scene);
        return fallback;
    }
    for (const auto& c : scene.cameras)
        if (c.name == name || c.node_name == name)
            return c;
    throw Error(Error::Kind::Usage, "--camera: no camera named '" + name +
                                        "' (the scene has: " + names_of(scene.cameras) + ")");
}

}  // namespace

void choose_sensor(const detail::SceneData& scene, const RenderSettings& settings,
                   SensorChoice& choice) {
    const SceneRenderDefaults& defaults = scene.defaults;
    if (!settings.irradiance_plane.empty()) {
        choice.plane = &find_plane(scene, settings.irradiance_plane);
        if (settings.width)
            throw Error(Error::Kind::Usage,
                        "--resolution: an irradiance plane's size is its cells (" +
                            std::to_string(choice.plane->cells[0]) + "x" +
                            std::to_string(choice.plane->cells[1]) + "), set in the scene");
        choice.width = choice.plane->cells[0];
        choice.height = choice.plane->cells[1];
        return;
    }
    choice.camera = &find_camera(scene, settings.camera, choice.fallback);
    choice.width = kDefaultImageWidth;
    choice.height = 0;
    if (settings.width) {
        choice.width = *settings.width;
        choice.height = settings.height.value_or(0);
    } else if (defaults.width) {
        choice.width = *defaults.width;
        choice.height = defaults.height.value_or(0);
    }
    if (choice.height != 0)
        return;
    // Not given: keep the camera's own aspect ratio.
    const double h = height_at_camera_aspect(*choice.camera, choice.width);
    if (!(h >= 1.0 && h <= kMaxResolution))
        throw Error(Error::Kind::Usage, "camera '" + choice.camera->name +
                                            "': its aspect ratio gives an image height of " +
                                            std::to_string(static_cast<long long>(h)) +
                                            " for width " + std::to_string(choice.width) +
                                            "; give --resolution WIDTHxHEIGHT");
    choice.height = static_cast<int>(h);
}

double height_at_camera_aspect(const CameraDesc& camera, int width) {
    return std::round(width / static_cast<double>(camera.natural_aspect()));
}

std::unique_ptr<Sensor> make_sensor(const SensorChoice& choice) {
    if (choice.plane)
        return std::make_unique<IrradiancePlaneSensor>(*choice.plane);
    return std::make_unique<CameraSensor>(*choice.camera, choice.width, choice.height);
}

}  // namespace fsdiff
