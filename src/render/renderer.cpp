// fsdiff::render: the camera, the tiles, the threads and the film.
//
// Work is split into 16x16-pixel tiles scheduled by TBB (and, for images of
// fewer than 64 tiles, each tile's samples into ranges: sample_chunks). Each
// pixel sample draws from its own random stream (core/rng.h), each range's
// samples are summed in sample order by one thread and the ranges in range
// order, so the image is bit-identical for any thread count.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "fsdiff/error.h"
#include "fsdiff/render.h"
#include "fsdiff/version.h"
#include "render/camera.h"
#include "render/diffraction_vertex.h"
#include "render/integrator.h"
#include "render/irradiance_plane.h"
#include "render/light_tracer.h"
#include "render/scene_data.h"

namespace fsdiff {

namespace {

constexpr int kTileSize = 16;

const CameraDesc& select_camera(const detail::SceneData& scene, const std::string& name,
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
    std::string known;
    for (const auto& c : scene.cameras)
        known += (known.empty() ? "" : ", ") + c.name;
    throw Error(Error::Kind::Usage, "--camera: no camera named '" + name + "' (the scene has: " +
                                        (known.empty() ? "none" : known) + ")");
}

void check_range(const char* what, int value, int lo, int hi) {
    if (value < lo || value > hi)
        throw Error(Error::Kind::Usage, std::string(what) + ": expected an integer in [" +
                                            std::to_string(lo) + ", " + std::to_string(hi) +
                                            "], got " + std::to_string(value));
}

struct TileCounters {
    RayCounters rays;
    DiffractionCounters diffraction;
    std::uint64_t invalid = 0, samples = 0;
};

// One pixel sample: the radiance of a camera ray or an irradiance-plane
// estimate, at raster position `raster`, with the pixel sample's own stream.
using PixelEstimator = std::function<Spectrum(vec2 raster, Rng&, TileCounters&)>;

// Renders one tile's pixels for the samples [s0, s1): the sum of each
// pixel's samples, in sample order, into sums[(y - y0) * kTileSize + (x - x0)].
struct TileRenderer {
    const PixelEstimator& estimate;
    std::uint64_t seed;
    int width, height;

    /// Returns false, leaving the tile unfinished, when stop() turns true
    /// (checked before every pixel, so Ctrl-C is seen within one pixel's samples).
    template <typename Stop>
    bool render(int x0, int y0, int s0, int s1, dvec3* sums, TileCounters& counters,
                const Stop& stop) const {
        const int x1 = std::min(x0 + kTileSize, width), y1 = std::min(y0 + kTileSize, height);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                if (stop())
                    return false;
                const auto pixel =
                    static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) + x;
                dvec3 sum(0.0);
                for (int s = s0; s < s1; ++s) {
                    Rng rng = Rng::for_sample(seed, pixel, static_cast<std::uint64_t>(s));
                    const vec2 raster(static_cast<float>(x) + rng.uniform(),
                                      static_cast<float>(y) + rng.uniform());
                    const Spectrum l = estimate(raster, rng, counters);
                    if (is_finite(l))
                        sum += dvec3(l);
                    else
                        ++counters.invalid;
                }
                sums[(y - y0) * kTileSize + (x - x0)] = sum;
                counters.samples += static_cast<std::uint64_t>(s1 - s0);
            }
        return true;
    }
};

// Work items: every tile, and for small images every tile's samples cut into
// `chunks` ranges, so that a radio map of a few cells still keeps every
// thread busy. The cut depends only on the image and spp, never on the
// thread count, and chunk sums are added in chunk order: the image is the
// same for any thread count. At 64 tiles and more there is one chunk, and
// each pixel's samples are one sum in sample order.
constexpr int kMinWorkItems = 64;

int sample_chunks(int tile_count, int spp) {
    return std::clamp((kMinWorkItems + tile_count - 1) / tile_count, 1, spp);
}

}  // namespace

Image render(const Scene& scene_handle, const RenderSettings& settings, RenderStats* stats_out,
             const RenderControl* control) {
    const detail::SceneData& scene = scene_handle.data();
    const auto& defaults = scene.defaults;

    const IrradiancePlaneDesc* plane_desc = nullptr;
    CameraDesc fallback;
    const CameraDesc* cam_desc = nullptr;
    if (!settings.irradiance_plane.empty()) {
        std::string known;
        for (const auto& p : scene.irradiance_planes) {
            if (p.name == settings.irradiance_plane)
                plane_desc = &p;
            known += (known.empty() ? "" : ", ") + p.name;
        }
        if (!plane_desc)
            throw Error(Error::Kind::Usage, "--irradiance-plane: no irradiance plane named '" +
                                                settings.irradiance_plane + "' (the scene has: " +
                                                (known.empty() ? "none" : known) + ")");
    } else {
        cam_desc = &select_camera(scene, settings.camera, fallback);
    }
    const int spp = settings.spp.value_or(defaults.spp.value_or(16));
    const int max_depth = settings.max_depth.value_or(defaults.max_depth.value_or(8));
    int width = 640, height = 0;
    if (plane_desc) {
        if (settings.width)
            throw Error(Error::Kind::Usage,
                        "--resolution: an irradiance plane's size is its cells (" +
                            std::to_string(plane_desc->cells[0]) + "x" +
                            std::to_string(plane_desc->cells[1]) + "), set in the scene");
        width = plane_desc->cells[0];
        height = plane_desc->cells[1];
    } else if (settings.width) {
        width = *settings.width;
        height = settings.height.value_or(0);
    } else if (defaults.width) {
        width = *defaults.width;
        height = defaults.height.value_or(0);
    }
    if (height == 0) {  // not given: keep the camera's own aspect ratio
        const double h = std::round(width / static_cast<double>(cam_desc->natural_aspect()));
        if (!(h >= 1.0 && h <= kMaxResolution))
            throw Error(Error::Kind::Usage, "camera '" + cam_desc->name +
                                                "': its aspect ratio gives an image height of " +
                                                std::to_string(static_cast<long long>(h)) +
                                                " for width " + std::to_string(width) +
                                                "; give --resolution WIDTHxHEIGHT");
        height = static_cast<int>(h);
    }
    check_range("spp", spp, 1, kMaxSpp);
    check_range("max-depth", max_depth, 0, kMaxDepth);
    check_range("width", width, 1, kMaxResolution);
    check_range("height", height, 1, kMaxResolution);
    const int threads = settings.threads > 0
                            ? settings.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    check_range("threads", threads, 1, 4096);

    IntegratorSettings integrator;
    integrator.max_depth = max_depth;
    integrator.russian_roulette_depth = settings.russian_roulette_depth;
    integrator.strategy = settings.strategy;
    // Diffraction runs when some material asks for it and the caller did
    // not turn it off; the parameters are checked even when it does not.
    const DiffractionConfig diffraction =
        resolve_diffraction(defaults.diffraction.overridden_by(settings.diffraction));
    const bool diffracting = scene.footprint && !settings.no_diffraction;
    if (diffracting)
        integrator.diffraction = &diffraction;

    Image image;
    image.width = width;
    image.height = height;
    image.channel_names =
        plane_desc ? std::vector<std::string>{"E"} : std::vector<std::string>{"R", "G", "B"};
    image.pixels.assign(static_cast<std::size_t>(width) * height * image.channels(), 0.0f);

    std::optional<Camera> camera;
    std::optional<IrradiancePlane> plane;
    PixelEstimator estimate;
    if (plane_desc) {
        plane.emplace(*plane_desc);
        estimate = [&](vec2 raster, Rng& rng, TileCounters& c) {
            return plane->sample(scene, integrator, raster, rng, c.rays, &c.diffraction);
        };
    } else {
        camera.emplace(*cam_desc, width, height);
        estimate = [&](vec2 raster, Rng& rng, TileCounters& c) {
            const CameraRay ray = camera->generate(raster);
            return trace_path(scene, integrator, ray.o, ray.d, rng, c.rays, &c.diffraction);
        };
    }

    const int tiles_x = (width + kTileSize - 1) / kTileSize;
    const int tiles_y = (height + kTileSize - 1) / kTileSize;
    const int tile_count = tiles_x * tiles_y;
    std::atomic<std::uint64_t> samples_done{0};
    const std::uint64_t samples_total = static_cast<std::uint64_t>(width) * height * spp;
    std::atomic<std::uint64_t> camera_rays{0}, bounce_rays{0}, shadow_rays{0}, invalid{0};
    std::atomic<bool> cancelled{false};
    std::mutex progress_mutex;

    const auto t0 = std::chrono::steady_clock::now();
    // An arena of `threads` slots (the calling thread included) bounds this
    // render's parallelism. TBB caps its pool at the core count; more threads
    // than cores (oversubscription) were asked for explicitly, so lift the
    // cap for the duration of this render.
    std::optional<tbb::global_control> oversubscribe;
    if (threads > tbb::info::default_concurrency())
        oversubscribe.emplace(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    const auto stop_requested = [&] {
        return cancelled.load(std::memory_order_relaxed) ||
               (control && control->cancel && control->cancel->load(std::memory_order_relaxed));
    };
    DiffractionStats diffraction_stats;
    const TileRenderer tiles{estimate, settings.seed, width, height};
    if (!(plane && plane->light_tracing())) {
        const int chunks = sample_chunks(tile_count, spp);
        constexpr std::size_t kTilePixels = kTileSize * kTileSize;
        // The mean of a tile's pixels from its chunks' sums, added in chunk order.
        const auto write_tile = [&](int tile, const dvec3* chunk_sums) {
            const int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
            for (int y = y0; y < std::min(y0 + kTileSize, height); ++y)
                for (int x = x0; x < std::min(x0 + kTileSize, width); ++x) {
                    const std::size_t local =
                        static_cast<std::size_t>((y - y0) * kTileSize + (x - x0));
                    dvec3 sum = chunk_sums[local];
                    for (int c = 1; c < chunks; ++c)
                        sum += chunk_sums[kTilePixels * static_cast<std::size_t>(c) + local];
                    const dvec3 mean = sum / static_cast<double>(spp);
                    const std::size_t pixel =
                        static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                        static_cast<std::size_t>(x);
                    // 3 channels: RGB; 1: the mean of the three (irradiance planes).
                    if (image.channels() == 1)
                        image.pixels[pixel] = static_cast<float>((mean.x + mean.y + mean.z) / 3.0);
                    else
                        for (int ch = 0; ch < 3; ++ch)
                            image.pixels[pixel * 3 + static_cast<std::size_t>(ch)] =
                                static_cast<float>(mean[ch]);
                }
        };
        // With several chunks, every (tile, chunk) has its own sums (fewer
        // than 64 tiles: at most 64 x 256 pixels' worth).
        std::vector<dvec3> chunk_sums(
            chunks > 1 ? static_cast<std::size_t>(tile_count * chunks) * kTilePixels : 0);
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<int>(0, tile_count * chunks, 1),
                [&](const tbb::blocked_range<int>& range) {
                    for (int item = range.begin(); item != range.end(); ++item) {
                        const int tile = item / chunks, chunk = item % chunks;
                        const int s0 =
                            static_cast<int>(static_cast<long long>(spp) * chunk / chunks);
                        const int s1 =
                            static_cast<int>(static_cast<long long>(spp) * (chunk + 1) / chunks);
                        std::array<dvec3, kTilePixels> own{};
                        dvec3* sums = chunks > 1
                                          ? chunk_sums.data() +
                                                (static_cast<std::size_t>(tile) * chunks + chunk) *
                                                    kTilePixels
                                          : own.data();
                        TileCounters counters;
                        if (!tiles.render((tile % tiles_x) * kTileSize,
                                          (tile / tiles_x) * kTileSize, s0, s1, sums, counters,
                                          stop_requested)) {
                            cancelled = true;
                            return;
                        }
                        if (chunks == 1)
                            write_tile(tile, own.data());
                        camera_rays += counters.rays.camera;
                        bounce_rays += counters.rays.bounce;
                        shadow_rays += counters.rays.shadow;
                        invalid += counters.invalid;
                        std::lock_guard<std::mutex> lock(progress_mutex);
                        counters.diffraction.add_to(diffraction_stats);
                        if (control && control->progress)
                            control->progress(samples_done += counters.samples, samples_total);
                    }
                },
                tbb::simple_partitioner());
        });
        if (chunks > 1 && !cancelled)
            for (int tile = 0; tile < tile_count; ++tile)
                write_tile(tile, chunk_sums.data() +
                                     static_cast<std::size_t>(tile) * chunks * kTilePixels);
    } else {
        std::vector<double> cells;
        arena.execute([&] {
            cells = trace_light_rays(
                scene, integrator, *plane, settings.seed, samples_total,
                [&] {
                    if (stop_requested())
                        cancelled = true;
                    return cancelled.load();
                },
                [&](std::uint64_t rays, const RayCounters& r, const DiffractionCounters& d) {
                    camera_rays += r.camera;
                    bounce_rays += r.bounce;
                    std::lock_guard<std::mutex> lock(progress_mutex);
                    d.add_to(diffraction_stats);
                    if (control && control->progress)
                        control->progress(samples_done += rays, samples_total);
                });
        });
        for (std::size_t c = 0; c < cells.size(); ++c)
            image.pixels[c] = static_cast<float>(cells[c]);
    }
    if (cancelled)
        throw Cancelled();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    image.metadata = {
        {"Software", std::string("fsdiff ") + version_string()},
        {"fsdiff:spp", std::to_string(spp)},
        {"fsdiff:seed", std::to_string(settings.seed)},
        {"fsdiff:max_depth", std::to_string(max_depth)},
        {plane_desc ? "fsdiff:irradiance_plane" : "fsdiff:camera",
         plane_desc ? plane_desc->name : cam_desc->name},
        {"fsdiff:render_seconds", std::to_string(seconds)},
        {"fsdiff:unit", plane_desc ? (plane_desc->hemisphere ? "planar irradiance W m^-2"
                                                             : "scalar irradiance W m^-2")
                                   : "radiance W m^-2 sr^-1"},
        {"fsdiff:diffraction", diffracting ? "on" : "off"}};
    if (diffracting) {
        char text[32];  // all significant digits: 500e-9 is not "0.000000"
        std::snprintf(text, sizeof text, "%.17g", diffraction.wavelength_m);
        image.metadata.emplace_back("fsdiff:wavelength_m", text);
    }
    if (stats_out) {
        RenderStats& st = *stats_out;
        st.render_seconds = seconds;
        st.camera_rays = camera_rays;
        st.bounce_rays = bounce_rays;
        st.shadow_rays = shadow_rays;
        st.samples = samples_total;
        st.invalid_samples = invalid;
        st.threads = threads;
        st.width = width;
        st.height = height;
        st.spp = spp;
        st.max_depth = max_depth;
        st.diffraction = diffracting;
        st.wavelength_m = diffracting ? diffraction.wavelength_m : 0.0;
        st.diffraction_stats = diffraction_stats;
    }
    return image;
}

}  // namespace fsdiff
