// fsdiff::render: settings resolved, the sensor and its film, the threads,
// and one of the two drivers: the tile scheduler (paths from the sensor,
// render/tile_scheduler.h) or light tracing (render/light_tracer.h).
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "fsdiff/error.h"
#include "fsdiff/render.h"
#include "fsdiff/version.h"
#include "render/camera_light_paths.h"
#include "render/diffraction_vertex.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/light_tracer.h"
#include "render/render_progress.h"
#include "render/scene_data.h"
#include "render/sensor.h"
#include "render/tile_scheduler.h"

namespace fsdiff {

namespace {

void check_range(const char* what, int value, int lo, int hi) {
    if (value < lo || value > hi)
        throw Error(Error::Kind::Usage, std::string(what) + ": expected an integer in [" +
                                            std::to_string(lo) + ", " + std::to_string(hi) +
                                            "], got " + std::to_string(value));
}

// The settings of one render, defaults filled and every value checked.
struct Resolved {
    SensorChoice sensor;
    int spp = 0, max_depth = 0, threads = 0;
    DiffractionConfig diffraction;
    bool diffracting = false;
    /// The camera's light paths as run (Diffracted without diffraction: Off).
    LightPaths light_paths = LightPaths::Off;
};

// Light paths: a camera's only, and a black background (it is not traced
// from, so the paths it lights would be lost).
LightPaths resolve_light_paths(const detail::SceneData& scene, const RenderSettings& settings,
                               const Resolved& r) {
    if (settings.light_paths == LightPaths::Off)
        return LightPaths::Off;
    if (!r.sensor.camera)
        throw Error(Error::Kind::Usage,
                    "--light-paths: is for cameras; an irradiance plane is light-traced by its "
                    "own `light_tracing` key in the scene");
    if (settings.light_paths == LightPaths::Diffracted && !r.diffracting)
        return LightPaths::Off;  // nothing diffracts: nothing for them to do
    if (!is_black(scene.background))
        throw Error(Error::Kind::Usage,
                    "--light-paths: needs a black background (the scene's background is not "
                    "traced from)");
    return settings.light_paths;
}

void resolve(const detail::SceneData& scene, const RenderSettings& settings, Resolved& r) {
    const SceneRenderDefaults& defaults = scene.defaults;
    choose_sensor(scene, settings, r.sensor);
    r.spp = settings.spp.value_or(defaults.spp.value_or(16));
    r.max_depth = settings.max_depth.value_or(defaults.max_depth.value_or(8));
    check_range("spp", r.spp, 1, kMaxSpp);
    check_range("max-depth", r.max_depth, 0, kMaxDepth);
    check_range("width", r.sensor.width, 1, kMaxResolution);
    check_range("height", r.sensor.height, 1, kMaxResolution);
    r.threads = settings.threads > 0
                    ? settings.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    check_range("threads", r.threads, 1, 4096);
    check_range("light_lobe_splits", settings.light_lobe_splits, 1, 64);
    check_range("camera_lobe_splits", settings.camera_lobe_splits, 1, 64);
    check_range("camera_lobe_lit_points", settings.camera_lobe_lit_points, 0, 64);
    check_range("connection-order", settings.connection_order, 1, 2);
    // Diffraction runs when some material asks for it and the caller did
    // not turn it off; the parameters are checked even when it does not.
    r.diffraction = resolve_diffraction(defaults.diffraction.overridden_by(settings.diffraction));
    r.diffracting = scene.footprint && !settings.no_diffraction;
    r.light_paths = resolve_light_paths(scene, settings, r);
    // A camera's connections are at its paths' first vertex, whose lobe
    // paths the light paths count: the two are not combined (yet).
    if (r.sensor.camera && settings.connections == Connections::Only)
        throw Error(Error::Kind::Usage,
                    "--connections only: is for irradiance planes (a camera uses mis or off)");
    if (r.sensor.camera && settings.connections != Connections::Off &&
        r.light_paths != LightPaths::Off)
        throw Error(Error::Kind::Usage,
                    "--connections: a camera's cannot be combined with --light-paths yet");
}

// Measures the sensor into the film with `threads` threads; false when stopped.
bool measure(const detail::SceneData& scene, const IntegratorSettings& integrator,
             const Sensor& sensor, std::uint64_t seed, int spp, int threads, Film& film,
             RenderProgress& progress, double& carried_light_paths) {
    // An arena of `threads` slots (the calling thread included) bounds this
    // render's parallelism. TBB caps its pool at the core count; more threads
    // than cores (oversubscription) were asked for explicitly, so lift the
    // cap for the duration of this render.
    std::optional<tbb::global_control> oversubscribe;
    if (threads > tbb::info::default_concurrency())
        oversubscribe.emplace(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    if (const IrradiancePlane* plane = sensor.light_traced_plane()) {
        std::vector<double> cells;
        arena.execute([&] {
            cells = trace_light_rays(scene, integrator, *plane, seed, progress.total(), progress);
        });
        if (progress.stopped())
            return false;
        film.set_all(cells);
        return true;
    }
    const PixelEstimator estimate = [&](const PixelSample& sample, Rng& rng, WorkCounters& c) {
        return sensor.estimate(scene, integrator, sample, rng, c.rays, &c.diffraction);
    };
    bool finished = false;
    arena.execute([&] { finished = render_tiles(estimate, seed, spp, film, progress); });
    if (!finished || integrator.light_paths == LightPaths::Off)
        return finished;
    std::vector<double> pixels;
    const std::uint64_t rays = static_cast<std::uint64_t>(film.width()) *
                               static_cast<std::uint64_t>(film.height()) *
                               static_cast<std::uint64_t>(spp);
    arena.execute([&] {
        pixels = trace_camera_light_paths(scene, integrator, *sensor.camera(), film.width(),
                                          film.height(), seed, rays, progress);
    });
    if (progress.stopped())
        return false;
    film.add_all(pixels);
    carried_light_paths = 0.0;
    for (const double v : pixels)
        carried_light_paths += v / 3.0;
    carried_light_paths *= static_cast<double>(spp);
    return true;
}

void add_metadata(Image& image, const Sensor& sensor, const Resolved& r, std::uint64_t seed,
                  double seconds) {
    image.metadata = {{"Software", std::string("fsdiff ") + version_string()},
                      {"fsdiff:spp", std::to_string(r.spp)},
                      {"fsdiff:seed", std::to_string(seed)},
                      {"fsdiff:max_depth", std::to_string(r.max_depth)},
                      sensor.kind_and_name(),
                      {"fsdiff:render_seconds", std::to_string(seconds)},
                      {"fsdiff:unit", sensor.unit()},
                      {"fsdiff:diffraction", r.diffracting ? "on" : "off"}};
    if (r.diffracting) {
        char text[32];  // all significant digits: 500e-9 is not "0.000000"
        std::snprintf(text, sizeof text, "%.17g", r.diffraction.wavelength_m);
        image.metadata.emplace_back("fsdiff:wavelength_m", text);
    }
}

}  // namespace

Image render(const Scene& scene_handle, const RenderSettings& settings, RenderStats* stats_out,
             const RenderControl* control) {
    const detail::SceneData& scene = scene_handle.data();
    Resolved r;
    resolve(scene, settings, r);
    IntegratorSettings integrator;
    integrator.max_depth = r.max_depth;
    integrator.russian_roulette_depth = settings.russian_roulette_depth;
    integrator.strategy = settings.strategy;
    integrator.connections = settings.connections;
    integrator.connection_order = settings.connection_order;
    // A camera's own paths leave the light paths' to them; only the light
    // paths split at lobes (a light-traced plane does not).
    integrator.light_paths = r.light_paths;
    integrator.light_lobe_splits =
        r.light_paths == LightPaths::Off ? 1 : settings.light_lobe_splits;
    integrator.camera_lobe_splits = settings.camera_lobe_splits;
    integrator.camera_lobe_lit_points = settings.camera_lobe_lit_points;
    static std::atomic<std::uint64_t> renders{0};
    integrator.render_id = ++renders;
    if (r.diffracting)
        integrator.diffraction = &r.diffraction;

    const std::unique_ptr<Sensor> sensor = make_sensor(r.sensor);
    Film film(sensor->width(), sensor->height(), sensor->channels());
    const std::uint64_t samples_total = static_cast<std::uint64_t>(film.width()) *
                                        static_cast<std::uint64_t>(film.height()) *
                                        static_cast<std::uint64_t>(r.spp);
    // Light paths trace as many rays as the camera traces pixel samples.
    RenderProgress progress(control,
                            r.light_paths == LightPaths::Off ? samples_total : 2 * samples_total);
    const auto t0 = std::chrono::steady_clock::now();
    double carried_light_paths = 0.0;
    if (!measure(scene, integrator, *sensor, settings.seed, r.spp, r.threads, film, progress,
                 carried_light_paths))
        throw Cancelled();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    add_metadata(film.image(), *sensor, r, settings.seed, seconds);
    if (stats_out) {
        RenderStats& st = *stats_out;
        progress.totals(st);
        st.render_seconds = seconds;
        st.samples = samples_total;
        st.threads = r.threads;
        st.width = film.width();
        st.height = film.height();
        st.spp = r.spp;
        st.max_depth = r.max_depth;
        st.carried_light_paths = carried_light_paths;
        st.diffraction = r.diffracting;
        st.wavelength_m = r.diffracting ? r.diffraction.wavelength_m : 0.0;
        // Every pixel holds spp samples: the mean of the film is the mean sample.
        if (!sensor->light_traced_plane())
            st.sample_mean = film.mean();
    }
    return film.take();
}

}  // namespace fsdiff
