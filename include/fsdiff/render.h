// Rendering a scene with the path tracer.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "fsdiff/image.h"
#include "fsdiff/scene.h"

namespace fsdiff {

/// Which estimators the path tracer combines at each vertex. Mis is the
/// renderer; the other two exist so tests can check that all three agree.
enum class Strategy {
    Mis,        ///< next-event estimation and BSDF sampling, power heuristic
    LightOnly,  ///< NEE only (emission found after non-delta BSDF samples is ignored)
    BsdfOnly,   ///< BSDF sampling only (delta lights are then invisible)
};

/// Edge connections (docs/ALGORITHM.md section 6b): directions at an
/// irradiance-plane cell aimed at the points of diffracting edges that
/// connect it to a light at first order. Experimental and off by default:
/// they lower the seed-to-seed noise in shadows but are still heavy-tailed
/// (docs/DIFFRACTION.md, "Edge connections"). Only (the connections and the
/// cell's light sampling alone) exists so tests and benchmarks can compare
/// the strategies.
enum class Connections {
    Off,   ///< the cell's own directions only
    Mis,   ///< connections and the cell's own directions, power heuristic
    Only,  ///< connections only (paths they cannot make are missed)
};

/// Light paths for a camera (docs/ALGORITHM.md section 6b): rays traced
/// from the lights, connected to the camera at each of their vertices and
/// added to the pixel they land in (the t = 1 strategy of bidirectional
/// path tracing, "light tracing"), beside the camera's own paths. Each
/// light path is counted by exactly one of the two: the weights are 0 or 1
/// by the kind of path (docs/DIFFRACTION.md, "Light paths for cameras").
/// Needs a black background (the background is not traced from).
enum class LightPaths {
    Off,  ///< camera paths only
    /// Light paths for the paths through a lobe that reach the camera from
    /// a non-delta surface (light bent into shadows, halos); camera paths
    /// for the rest
    Diffracted,
    /// Light paths for every path that reaches the camera from a lobe or a
    /// non-delta surface; camera rays see emission directly, and what
    /// delta surfaces show (for comparisons)
    All,
};

/// Limits of the settings (shared by the library, the CLI and the scene schema).
constexpr int kMaxSpp = 1 << 24;
constexpr int kMaxResolution = 1 << 15;
constexpr int kMaxDepth = 1024;

struct RenderSettings {
    std::optional<int> spp;            ///< samples per pixel (default: scene, else 16)
    std::optional<int> max_depth;      ///< scattering events per path (default: scene, else 8)
    std::optional<int> width, height;  ///< default: scene, else camera aspect at 640 wide
    int threads = 0;                   ///< 0: all hardware threads
    std::uint64_t seed = 0;
    std::string camera;              ///< camera or camera-node name; empty: the first camera
    int russian_roulette_depth = 3;  ///< paths shorter than this are never terminated early
    Strategy strategy = Strategy::Mis;
    /// Edge connections at irradiance-plane cells (with diffraction only).
    Connections connections = Connections::Off;
    /// Their highest order (at cells and at a camera path's first vertex):
    /// 1 (a light and one edge), or 2 (also pairs of edges where no single
    /// edge connects, with relays at the paths' first lobe;
    /// docs/ALGORITHM.md section 6b, "Second order").
    int connection_order = 2;
    /// Light paths for a camera (not for an irradiance plane: its own
    /// `light_tracing` key chooses).
    LightPaths light_paths = LightPaths::Off;
    /// A light path leaves each lobe in this many directions, each with
    /// 1/n of its power (splitting: the lobe costs far more than a ray).
    int light_lobe_splits = 4;
    /// A camera path leaves its first lobe (an edge the camera sees) in
    /// this many directions, each with 1/n of the throughput: such an edge
    /// glows with the lit surfaces it bends towards the camera, found by
    /// the lobe's continuations (its next-event estimation stays one).
    /// (docs/DIFFRACTION.md, "Second order for cameras, and edges the
    /// camera sees".)
    int camera_lobe_splits = 4;
    /// That lobe also connects to this many points where rays of the
    /// lights at a point meet lit, non-diffracting surfaces (the lit ground
    /// the edge bends towards the camera), combined with the continuations
    /// by MIS (docs/ALGORITHM.md section 6, "Lit surfaces through an edge
    /// the camera sees"); 0: none.
    int camera_lobe_lit_points = 4;
    /// Replaces the scene's diffraction parameters field by field.
    DiffractionParameters diffraction;
    /// Render as if no material had diffraction enabled.
    bool no_diffraction = false;
    /// Render this irradiance plane (by name) instead of a camera: the image
    /// then has one channel "E", W m^-2, and its size is the plane's cells.
    std::string irradiance_plane;
};

/// What the diffraction code did during a render (`--stats`); times are
/// summed over threads, in seconds.
struct DiffractionStats {
    std::uint64_t footprint_queries = 0;  ///< hits on diffracting geometry that asked
    std::uint64_t footprint_skips = 0;    ///< ... and found no candidate edge
    std::uint64_t lobes = 0;              ///< non-empty lobes built
    std::uint64_t lobe_edges = 0;         ///< edge pieces summed over lobes
    double quality_sum = 0;               ///< sum of Q over lobes
    std::uint64_t diffracted = 0;         ///< paths continued through a lobe
    std::uint64_t no_exit_point = 0;      ///< lobe chosen, no exit point found: the path ends
    /// continuations drawn from second-order relays (edge connections)
    std::uint64_t relayed = 0;
    /// Seconds (wall clock, summed over threads: on a loaded machine they
    /// include the time a thread waited for a core; core/phase_clock.h) in
    /// footprint queries, lobe constructions, and a lobe's exit point,
    /// next-event estimation and continuations.
    double query_seconds = 0, build_seconds = 0, eval_seconds = 0;
};

/// Numbers a render reports (`--stats`). Times in seconds.
struct RenderStats {
    double load_seconds = 0;   ///< filled by the caller that loaded the scene
    double build_seconds = 0;  ///< BVH and light set-up
    double render_seconds = 0;
    double write_seconds = 0;  ///< filled by the caller that writes outputs
    std::uint64_t camera_rays = 0;
    std::uint64_t bounce_rays = 0;
    std::uint64_t shadow_rays = 0;
    std::uint64_t samples = 0;
    std::uint64_t invalid_samples = 0;  ///< NaN/Inf path contributions dropped
    /// The largest single pixel sample and the mean of all of them (each
    /// sample as the mean of its channels, in the sensor's unit: W m^-2
    /// sr^-1 or W m^-2). Their ratio says how heavy-tailed the estimate is:
    /// a firefly is a sample far above the mean. Both 0 for a light-traced
    /// plane (it has no pixel samples).
    double sample_max = 0, sample_mean = 0;
    /// What each strategy carried: the sums over all pixel samples of their
    /// contributions (each as the mean of its channels, the sensor's unit)
    /// from an irradiance-plane cell's light sampling, from the paths traced
    /// from the sensor in its own directions (a camera's are all here), and
    /// from edge connections, and from a camera's light paths (the sum of
    /// their part of each pixel, times spp: on the scale of the others).
    /// 0 for a light-traced plane.
    double carried_cell_light = 0, carried_paths = 0, carried_connections = 0,
           carried_light_paths = 0;
    int threads = 0;
    int width = 0, height = 0, spp = 0, max_depth = 0;
    bool diffraction = false;  ///< the render simulated diffraction
    double wavelength_m = 0;   ///< its wavelength (0 if none)
    DiffractionStats diffraction_stats;
    std::uint64_t rays() const { return camera_rays + bounce_rays + shadow_rays; }
};

/// The `fsdiff render --stats` object as JSON text (indented by 2, with a
/// final newline): the version, `scene_name` as the caller gave it, the
/// image size, spp, depth, threads, the seconds of each phase, the rays by
/// kind, the samples, with diffraction the wavelength, the lobe counters
/// and their times, the invalid samples, and samples and rays per second
/// of the render phase.
std::string render_stats_json(const RenderStats& stats, const std::string& scene_name);

/// Lets a caller watch and stop a render from another thread.
struct RenderControl {
    /// Called from worker threads (serialised) with finished/total pixel
    /// samples, after every tile.
    std::function<void(std::uint64_t done, std::uint64_t total)> progress;
    /// Set to true to stop; render() then throws fsdiff::Cancelled.
    const std::atomic<bool>* cancel = nullptr;
};

/// Renders the selected camera of `scene` into an RGB radiance image.
/// Deterministic: the same settings and seed give a bit-identical image
/// for any thread count. Throws fsdiff::Error (Usage) for impossible
/// settings (unknown camera, spp < 1, ...).
Image render(const Scene& scene, const RenderSettings& settings, RenderStats* stats = nullptr,
             const RenderControl* control = nullptr);

}  // namespace fsdiff
