// One scattering event of a path, shared by the path tracer (radiance
// transport, paths from a sensor) and the light tracer (importance
// transport, rays from the lights): the choice between the diffraction
// lobe and the surface's shader (render/diffraction_vertex.h), the lobe's
// exit point, and the sampled continuation.
//
// The path's throughput `beta` is dimensionless in radiance transport and
// in watts in importance transport (a light ray's power). Next-event
// estimation is the caller's (VertexLighting): scatter() calls it at the
// vertex after the exit point and before the continuation is drawn. In
// radiance transport without a camera's light paths it calls both the
// lobe's and the shader's at a vertex with a lobe, whichever continues
// (docs/ALGORITHM.md section 6, "Both parts' light"); otherwise the
// branch's own.
//
// Transport modes differ only where a shader is not symmetric: a refraction
// changes radiance by 1 / eta^2 (a shader's sample weight includes it,
// shaders/bsdf.h), importance not, so in importance transport the weight is
// multiplied by eta^2 again. Lobes are used as they are in both modes (their
// measured reciprocity: docs/ALGORITHM.md section 6).
#pragma once

#include <optional>

#include <vector>

#include "core/math.h"
#include "core/rng.h"
#include "diffraction/lobe.h"
#include "render/integrator.h"
#include "render/interaction.h"
#include "render/scene_data.h"
#include "shaders/bsdf.h"

namespace fsdiff {

struct DiffractionCounters;
class EdgeConnection;

enum class Transport {
    Radiance,    ///< paths from a sensor; beta is dimensionless
    Importance,  ///< rays from a light; beta is in W
};

/// The path's state between vertices.
struct PathState {
    vec3 o{0.0f}, d{0.0f};  ///< the next ray: origin (world, m) and unit direction
    Spectrum beta{1.0f};    ///< throughput
    bool specular = true;   ///< the ray was chosen by a delta lobe (or is the sensor's ray)
    float prev_pdf = 0.0f;  ///< its density per unit solid angle, for MIS at emission it hits
    vec3 prev_p{0.0f};      ///< where it was chosen
    int diffractions = 0;   ///< lobes the path has passed through
    /// Take no lobe: at a diffracting hit the shader continues with 1 - D
    /// of the throughput (the lobe's paths are a camera's light paths',
    /// render/camera_light_paths.h).
    bool surface_only = false;
    /// The throughput a shader choice was made with (before its BSDF
    /// weight), for strategies that leave that vertex in another direction.
    Spectrum vertex_beta{0.0f};
    /// The second-order relays of the sensor point the path started at
    /// (render/edge_connection.h), while its next hit is its first: a lobe
    /// there draws its continuation from the mixture (1 - kRelayShare) lobe
    /// + kRelayShare relays. Null otherwise.
    const EdgeConnection* relays = nullptr;
    /// The three numbers that draw from the relays there (the pixel
    /// sample's, core/pixel_positions.h), or null: the path's stream.
    const glm::dvec3* relay_choice = nullptr;
    /// The directions the lobe this ray left was left in, when that lobe
    /// also connected to light-traced points of lit surfaces
    /// (VertexLighting::at_lobe_lit_points): the light sample at the ray's
    /// next vertex then shares its paths with those connections. 0: none.
    int lit_point_directions = 0;
};

/// A lobe's exit point (diffraction::Lobe::sample_exit_point) and the
/// points it drew to find it (for targeted_exit, diffraction_vertex.h):
/// when it found none (`point` empty: the path ends there), all 64, and
/// the lobe's next-event estimation through exit points aimed at a point
/// still runs, so that its mean is the model's (lobe.h).
struct LobeExit {
    std::optional<vec3> point;  ///< world, m
    int attempts = 1;
};

/// Next-event estimation at the vertex scatter() is at; each function adds
/// its estimate itself (times path.beta) and may use random numbers.
class VertexLighting {
  public:
    /// Whether it estimates anything at all (false: no lights, or a
    /// strategy without light sampling).
    virtual bool active() const { return true; }
    /// At a lobe's exit point: `scale` the factor on the lobe's value, 1 / P
    /// (P the lobe's probability) where the lobe's branch makes the vertex's
    /// estimate alone, 1 where both parts' are made (scatter()).
    virtual void at_lobe_exit(const diffraction::Lobe& lobe, const LobeExit& exit, double scale,
                              const PathState& path) = 0;
    /// At a surface: wo_local is -path.d in the shading frame of `it`.
    virtual void at_surface(const Interaction& it, const vec3& wo_local, const PathState& path) = 0;
    /// At a lobe whose `directions` continuations are drawn from the lobe
    /// alone, after at_lobe_exit (`exit_attempts`: LobeExit::attempts):
    /// connections of the lobe to points that light rays meet on lit
    /// surfaces (render/integrator.cpp). Returns whether it made them; then
    /// the continuations carry PathState::lit_point_directions.
    virtual bool at_lobe_lit_points(const diffraction::Lobe&, int /*exit_attempts*/,
                                    double /*scale*/, int /*directions*/, const PathState&) {
        return false;
    }

  protected:
    ~VertexLighting() = default;
};

/// Scatters the path at the hit `it` of its ray (path.o, path.d): through a
/// lobe when diffraction is on and chooses one, else through the shader;
/// updates `path` to the next ray. `lighting` may be null (no next-event
/// estimation), `dc` when settings.diffraction is. Returns false when the
/// path ends here (absorbed, no exit point, a sample that carries nothing).
/// With `splits` and n = `split_directions` > 1 (light rays:
/// IntegratorSettings::light_lobe_splits; a camera path's first lobe:
/// camera_lobe_splits), a lobe is left in n directions drawn independently,
/// each with 1/n of the throughput: `path` takes the first that carries
/// something, the others are appended to `splits`. The vertex's next-event
/// estimation is one, before them.
bool scatter(const detail::SceneData& scene, const IntegratorSettings& settings, Transport mode,
             const Interaction& it, PathState& path, Rng& rng, DiffractionCounters* dc,
             VertexLighting* lighting, std::vector<PathState>* splits = nullptr,
             int split_directions = 1);

/// Russian roulette after the path's (depth + 1)-th scattering event: from
/// settings.russian_roulette_depth on, the path survives with probability
/// q = min(0.95, max(beta) / reference) and beta is divided by q
/// (`reference`: 1 in radiance transport, the ray's start power in
/// importance transport, where beta is in watts). Returns false when the
/// path ends.
bool survive_russian_roulette(const IntegratorSettings& settings, int depth, float reference,
                              PathState& path, Rng& rng);

}  // namespace fsdiff
