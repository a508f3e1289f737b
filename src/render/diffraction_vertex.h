// Free-space diffraction inside the path tracer (docs/ALGORITHM.md sections 6-7,
// decisions in docs/DIFFRACTION.md, "In the renderer").
//
// At a hit on the front face of a diffracting material, the beam is the
// arriving ray: its point p (the hit) and its direction of travel d (for a
// camera path, the direction the path arrives with; the lobe is built
// backwards, as for any BSDF of a unidirectional tracer). The footprint
// query (geometry/footprint_query.h) gathers the obstacle within R_f of the
// beam axis; without a silhouette candidate there is no lobe and the hit is
// an ordinary surface hit, having used no random number.
//
// Energy. The power the obstacle intercepts (the path's throughput at the
// hit) is split: the lobe scatters the fraction int g (about D, S3.1)
// forward, through the obstacle's silhouette; the surface's shader gets
// the rest, (1 - D) of it. So the vertex's scattering function is
// g_omega + (1 - D) f_shader, whose albedo is int g + (1 - D) rho <= 1
// because int g <= D for every lobe measured (docs/DIFFRACTION.md).
//
// Choice. The lobe is taken with probability
//   P = D / (D + (1 - D) rho_hint)
// (rho_hint the material's largest reflectance), the shader with 1 - P,
// and each branch's continuation divides by its probability. The choice
// is made before the next-event estimation, which in a path from a sensor
// estimates both parts' light whichever branch continues
// (render/scatter.cpp; light rays and a camera's light paths: the
// branch's own).
//
// Units: lengths m, wavelengths m, times s.
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "diffraction/lobe.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "geometry/footprint_query.h"
#include "render/scene_data.h"

namespace fsdiff {

/// The resolved parameters of a render with diffraction.
struct DiffractionConfig {
    double wavelength_m = 0;
    double sigma_m = 0;        ///< beam sigma, m
    double far_field_m = 0;    ///< minimum length of the arriving segment, m
    int max_diffractions = 0;  ///< per path
    diffraction::ApertureSettings aperture;
    diffraction::LobeSettings lobe;
    double footprint_radius() const { return aperture.footprint_sigmas * sigma_m; }
};

/// Fills the defaults of DiffractionParameters and checks every value;
/// throws fsdiff::Error (Usage) naming the bad one.
DiffractionConfig resolve_diffraction(const DiffractionParameters& parameters);

/// Per-thread counters, summed into DiffractionStats.
struct DiffractionCounters {
    std::uint64_t queries = 0, skips = 0, lobes = 0, edges = 0, diffracted = 0, no_exit = 0,
                  relayed = 0;
    double quality_sum = 0;
    double query_seconds = 0, build_seconds = 0, eval_seconds = 0;  ///< wall, core/phase_clock.h
    void add_to(DiffractionStats& s) const;
};

/// The lobe of the beam (p, d) (world, m; d unit) through `query`; false,
/// leaving `lobe` untouched, when the footprint holds no silhouette edge or
/// the lobe is empty. Uses no random numbers. Thread-safe.
bool build_lobe(const FootprintQuery& query, const DiffractionConfig& config, const glm::dvec3& p,
                const glm::dvec3& d, diffraction::Lobe& lobe, DiffractionCounters& counters);

/// Probability of taking the lobe at a vertex with diffracted ratio D
/// (clamped to [0, 1]) and shader reflectance hint rho (see above).
double lobe_choice_probability(double diffracted_ratio, double reflectance_hint);

/// The whole decision at a hit of a ray from `o` along `d` at `p` (front
/// normal `ng`) on `material`, after `diffractions` earlier diffractions:
/// whether a lobe exists (then `lobe` holds it), its D, the probability P
/// of continuing through it (0 with `surface_only`: the lobe's paths are
/// another strategy's, render/camera_light_paths.h) and whether it was
/// taken. The shader's continuation then carries (1 - D) / (1 - P) of the
/// throughput. Uses one random number, and only when a lobe exists and
/// `surface_only` is false.
struct LobeChoice {
    bool exists = false;
    double diffracted_ratio = 0;  ///< D, clamped to [0, 1]
    double probability = 0;       ///< P
    bool taken = false;
    /// The factor on the shader's continuation's throughput.
    float surface_factor() const {
        return static_cast<float>((1.0 - diffracted_ratio) / (1.0 - probability));
    }
};
LobeChoice choose_lobe(const FootprintQuery& query, const DiffractionConfig& config,
                       const detail::Material& material, const vec3& p, const vec3& ng,
                       const vec3& o, const vec3& d, int diffractions, bool surface_only,
                       diffraction::Lobe& lobe, Rng& rng, DiffractionCounters& counters);

/// Where a connection of a lobe to the point `target` (a point light, a
/// pinhole camera; world, m) leaves from, and the factor on its value:
/// lobe.sample_exit_point_toward's point, its weight times the attempts
/// the lobe's own exit point took (docs/ALGORITHM.md section 5, "Exit
/// points for connections"). factor 0: the connection carries nothing.
/// Uses four random numbers.
struct TargetedExit {
    vec3 point{0.0f};
    float factor = 0;
};
TargetedExit targeted_exit(const diffraction::Lobe& lobe, int exit_attempts, const vec3& target,
                           Rng& rng);

/// The lobe towards the unit direction w (world): its value per unit solid
/// angle, g_xi cos(theta_o) times `scale`, and (with `with_pdf`; the costly
/// part) its own density per unit solid angle, pdf_xi cos(theta_o)
/// (lobe.h). Both 0 where w leaves behind the aperture (cos(theta_o) <= 0).
struct LobeValue {
    double g = 0, pdf = 0;
};
LobeValue lobe_toward(const diffraction::Lobe& lobe, const glm::dvec3& w, double scale,
                      bool with_pdf = true);

/// A lobe sample from `exit` (a point from lobe.sample_exit_point): the new
/// direction, the factor for the throughput (weight / P, `scale` = 1 / P)
/// and the sample's density per unit solid angle (for MIS); false if the
/// sample carries nothing.
struct LobeContinuation {
    vec3 d{0.0f};
    float throughput_factor = 0, pdf = 0;
};
bool sample_lobe_direction(const diffraction::Lobe& lobe, double scale, Rng& rng,
                           LobeContinuation& out);

}  // namespace fsdiff
