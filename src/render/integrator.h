// Unidirectional path tracing with next-event estimation and multiple
// importance sampling (power heuristic, beta = 2) between light sampling and
// BSDF sampling; Russian roulette after a minimum depth.
//
// Measures: every density is per unit solid angle at the shading point.
// Radiance in W m^-2 sr^-1. Depth counts scattering events: with
// max_depth = 0 only directly visible emission is seen.
#pragma once

#include <cstdint>

#include "core/math.h"
#include "core/pixel_positions.h"
#include "core/rng.h"
#include "fsdiff/render.h"
#include "render/scene_data.h"

namespace fsdiff {

struct RayCounters {
    std::uint64_t camera = 0, bounce = 0, shadow = 0;
    /// Sums of what each strategy carried (fsdiff/render.h RenderStats).
    double carried_cell_light = 0, carried_paths = 0, carried_connections = 0;
};

struct DiffractionConfig;
struct DiffractionCounters;
class EdgeConnection;
class PixelConnections;

/// The most light samples a lobe's next-event estimation takes.
constexpr int kMaxLobeLightSamples = 8;

struct IntegratorSettings {
    int max_depth = 8;
    int russian_roulette_depth = 3;
    Strategy strategy = Strategy::Mis;
    /// Null: no diffraction (the plain path tracer). Otherwise hits on the
    /// front faces of diffracting materials may scatter through a lobe
    /// (render/diffraction_vertex.h); needs scene.footprint.
    const DiffractionConfig* diffraction = nullptr;
    /// Edge connections at irradiance-plane cells, with diffraction.
    Connections connections = Connections::Off;
    /// RenderSettings::connection_order.
    int connection_order = 2;
    /// A camera's paths beside its light paths (render/camera_light_paths.h):
    /// they leave the paths the light paths count to them (Off for every
    /// other sensor; light rays do not read it).
    LightPaths light_paths = LightPaths::Off;
    /// Directions a light ray leaves a lobe in (splitting: building the
    /// lobe is the costly part, a direction is cheap), each with 1/n of
    /// its power. Only light rays split (render/scatter.h); a light-traced
    /// plane's use 1.
    int light_lobe_splits = 1;
    /// Directions a camera path leaves its first lobe in (an edge the
    /// camera sees), each with 1/n of the throughput; RenderSettings.
    int camera_lobe_splits = 1;
    /// Lit points a camera path's first lobe connects to; RenderSettings.
    int camera_lobe_lit_points = 0;
    /// A path's next-event estimation at a lobe takes one light sample per
    /// this many of the lobe's edge pieces (at least one, at most
    /// kMaxLobeLightSamples), each with 1/n of the weight; 0: one sample.
    /// (render/integrator.cpp; docs/ALGORITHM.md section 6.)
    int lobe_pieces_per_light_sample = 4;
    /// Unique to each render (for caches that live beyond one sample).
    std::uint64_t render_id = 0;
};

/// How the path's first ray was chosen, for the MIS weight of emission it
/// hits. A camera ray is `specular` (emission seen directly has weight 1);
/// an irradiance-plane cell samples its ray with a density per unit solid
/// angle (`pdf`) that competes with its own next-event estimation.
struct PathStart {
    bool specular = true;
    float pdf = 0.0f;
    /// Whether emission or background met by the first ray counts (false:
    /// that one-segment path belongs to another strategy).
    bool first_emission = true;
    /// Multiplies the throughput from the first hit on: the MIS weight of
    /// the first direction for paths of two or more segments.
    float continuation_weight = 1.0f;
    /// A camera path's edge connections at its first vertex (prepared for
    /// its pixel, render/pixel_connections.h: those of the surface the
    /// vertex lies on), or null: where that vertex is a non-delta shader
    /// choice, one more direction is drawn from them and combined with the
    /// BSDF's by the power heuristic, as at a cell.
    PixelConnections* first_vertex = nullptr;
    /// The pixel sample whose stratified numbers (core/pixel_positions.h)
    /// draw that direction and its path's relays, and the first lobe's lit
    /// points; not null where first_vertex is not (null: no lit points).
    const PixelSample* first_vertex_numbers = nullptr;
    /// Receives what first_vertex's directions carried (part of the
    /// result), for --stats; may be null.
    Spectrum* first_vertex_part = nullptr;
    /// The sensor point's second-order relays (render/edge_connection.h)
    /// for a lobe at the first hit, or null.
    const EdgeConnection* relays = nullptr;
    /// The three numbers that draw from those relays (the pixel sample's),
    /// or null: the path's stream.
    const glm::dvec3* relay_choice = nullptr;
    /// A lobe at the first hit is left in this many directions, each the
    /// rest of a path from there with 1/n of the throughput (splitting; not
    /// beside a camera's light paths, which count some of those paths).
    int first_lobe_splits = 1;
    /// A lobe at the first hit also connects to this many points that
    /// light rays meet on lit surfaces, combined with its continuations by
    /// MIS (render/integrator.cpp; docs/ALGORITHM.md section 6, "Lit
    /// surfaces through an edge the camera sees"); 0: none.
    int first_lobe_lit_points = 0;
};

/// Radiance arriving at o along -d (d: unit direction of the first ray).
/// `diffraction_counters` may be null when settings.diffraction is.
Spectrum trace_path(const detail::SceneData& scene, const IntegratorSettings& settings, vec3 o,
                    vec3 d, Rng& rng, RayCounters& counters,
                    DiffractionCounters* diffraction_counters = nullptr,
                    const PathStart& start = {});

}  // namespace fsdiff
