// Edge connections (docs/ALGORITHM.md section 6b): a proposal for the
// direction of a sensor's ray that aims at the points of the scene's
// diffracting edges through which light from a light reaches the sensor
// point x at first order, so that paths into geometric shadows are
// constructed on purpose instead of found by chance.
//
// The proposal. For a light anchored at y (render/light.h LightAnchor) and a
// straight edge a + t u, 0 <= t <= L, the stationary (Keller-cone) point
// t* is where the rays y -> e and e -> x make the same angle with u. In
// coordinates along the edge (z) and distance from its line (rho) it is in
// closed form, t* = (rho_x z_y + rho_y z_x) / (rho_x + rho_y) (for a
// directional light travelling along l: z_x - rho_x cos(beta) / sin(beta),
// cos(beta) = l . u). Along the edge the lobe of a beam of width sigma is
// about 1 / (k sigma) wide in direction cosines, which is
//   dt = r_xe r_ey / ((r_xe + r_ey) k sigma sin^2(beta))
// along the edge (r_ey -> infinity for a directional light). For a light at
// a point, whose lobe exit points are aimed at it (render/integrator.cpp),
// the beams that reach it are wider along the edge: any beam whose
// footprint on the edge (sigma / sin(beta) long) holds a point from which
// the light lies on the beam's cone, w_exit = 2 sigma r_xe / (sin(beta)
// (r_xe + r_ey)) around t*. The proposal draws t from a Cauchy density
// centred on t* with scale hypot(dt, w_exit) / 2 (share
// 1 - kConnectionWideShare; else kConnectionWideScale times wider),
// truncated to the edge, and a distance
// h from the edge into the face x sees (measured in the face), exponential
// with scale kConnectionDepthSigmas sigma / f, truncated to h <= R_f / f,
// f = max(sqrt(1 - (m . d*)^2), 0.05) (d* the direction from x to the
// stationary point: h f is the beam's distance from the edge, so on a face
// seen at grazing incidence the whole of its width within R_f of the edge
// is reached). The point q = a + t u + h m on the face's plane gives the
// direction w = (q - x) / |q - x|; its density per unit solid angle at x is
//   pdf_w = pdf_t pdf_h |q - x|^2 / |n . w|.
// Forward component. Where a beam from x travelling as the light does past
// the edge (along f0 = the direction from the stationary point to the
// light) still meets the face within R_f of the edge (b* = r_xe
// sin(deflection) < R_f: cells near the shadow boundary), the lobe there
// sends its near-forward part towards the light, and that part (~ 1 / xi^2
// outside the 0th-order mask) outweighs the stationary point's. Half of
// such an entry's draws are then directions f0 + xi_par e_par + xi_perp
// e_perp (normalised; e_par the edge direction across f0): xi_perp a
// Cauchy of scale 1 / (k sigma) truncated to 2 R_f / r_xe, xi_par one of
// the cone's width; the density is the tangent plane's over cos^3 of the
// angle to f0 (edge_connection.cpp, place_forward).
// The proposal is this over (light, edge) entries chosen with fixed
// probabilities, so its density can be evaluated for any direction: the
// ray x + s w crosses each entry's face plane at one q.
//
// Entries. prepare() lists, for a reference point x0 (an irradiance-plane
// cell's centre) and each light x0 does not see directly (where it does,
// the diffracted light beside the direct light is left to the cell's own
// directions, and connections cost nothing per sample), the (light, edge)
// pairs whose edge is a silhouette seen from x0 (exactly one of its faces
// fronts x0), whose stationary point lies
// on the edge (within the Cauchy's reach) and is visible from x0 and from
// the light (two shadow rays, just off the edge). Each gets a probability
// pmf(light) w / sum w with w an estimate of the edge's first-order power
// (UTD's spreading and the 1/delta^2 fall-off of the diffraction
// coefficient with the deflection delta):
//   w = 1 / (r_xe r_ey (r_xe + r_ey) sin^2(beta) (delta^2 + delta0^2)).
// Probabilities depend on x0 only; t*, dt and the face geometry are
// recomputed at each sample's own x, identically in sample() and pdf().
//
// Whatever the ray from x meets is then scattered by the path tracer as
// always (a lobe at the hit, its next-event estimation); the proposal only
// changes the density of the first direction, and the sensor combines it
// with its own sampling by MIS (render/irradiance_plane.cpp).
//
// Second order (pairs; docs/ALGORITHM.md section 6b, "Second order").
// Where light reaches x only through two edges (over a roof, round two
// corners of a block), prepare() also lists (light, e1, e2) entries: e1 a
// silhouette seen from x0, e2 one seen from e1's side, and the path
// x0 -> q1 -> q2 -> y stationary on both edges (alternating the closed form
// of one edge, four rounds; q1 clamped to e1, q2 within 5 % of e2's length
// of it), its three segments unblocked. Such an entry
// draws the first direction as a first-order entry of e1 whose light is a
// point just off e2 at q2 (fixed by x0). At the first lobe of a path from
// the point (whichever strategy drew its direction), relays() gives the
// first-order proposal, at the lobe's exit point, of the entries' second
// edges whose first edge passes within R_f + sigma of the lobe's beam
// point; the lobe's continuation is drawn from the mixture (1 - kRelayShare)
// lobe + kRelayShare relays, with the mixture's density (render/scatter.cpp).
// Pairs are listed only for a light no first-order entry of the point
// reaches; their weights are those of two first-order edges in a row,
//   w = 1 / (r1 r2 r3 (r1 + r2 + r3) prod_i sin^2(beta_i) (delta_i^2 + delta0^2)).
//
// Units: metres, radians, densities per unit solid angle.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "render/integrator.h"
#include "render/scene_data.h"

namespace fsdiff {

/// Scale of the proposal's distance from the edge, in beam sigmas across
/// the beam (in the face: divided by the foreshortening f).
constexpr double kConnectionDepthSigmas = 1.0;
/// The proposal along the edge is a mixture of Cauchy densities of scale
/// dt / 2 and this many times wider (defensive: the lobe's along-edge
/// profile is only estimated) ...
constexpr double kConnectionWideScale = 10.0;
/// ... the wide one with this share. At the street canyon's first-order
/// cells the draws more than 0.03 off the cone (half of them at a share
/// of 1/2) carried 2 % of the light; at 0.5 / 0.2 / 0.1 / 0.05 / 0.02 the
/// median seed-to-seed difference of the cells at -80 to -100 dB was
/// 1.17 / 0.91 / 0.87 / 0.93 / 0.96 dB (64 paths, sigma = 5 lambda).
constexpr double kConnectionWideShare = 0.1;
/// The share of an entry's draws that go to its forward component (where
/// it has one, edge_connection.cpp place_forward).
constexpr double kConnectionForwardShare = 0.5;
/// delta0 of the entries' weights, rad.
constexpr double kConnectionDeflectionFloor = 0.05;
/// The share of the continuation at a point's paths' first lobe drawn from
/// its relays (where it has any near that lobe); the rest is the lobe's own
/// sampling, so that no continuation's weight exceeds ten times the lobe's
/// own. Behind the street canyon's blocks (64 paths, σ = 5 λ) the median
/// seed-to-seed difference was 5.7, 4.2, 3.6 and 3.5 dB at 0.5, 0.75, 0.9
/// and 0.97 (first version); with the connections' wide share 0.1 and the
/// relays' narrower Cauchy, 2.23 dB at 0.9 and 2.10 at 0.97, but at 0.97
/// the relays' emitter test (edge_connection_render_test) is 1.5 times
/// noisier: MIS at area lights weighs the continuations by the lobe's own
/// density, which the relays' draws seldom have.
constexpr double kRelayShare = 0.9;

/// The beam's parameters the proposal needs (from DiffractionConfig).
struct ConnectionBeam {
    double k = 0;                 ///< wavenumber, rad/m
    double sigma = 0;             ///< beam sigma, m
    double footprint_radius = 0;  ///< R_f, m
    /// Shortest arriving segment that builds a lobe (DiffractionConfig), m.
    double far_field = 0;
};

/// Whether a render's sensors draw edge connections: diffraction on,
/// connections not Off, and a scene with diffracting edges and lights.
bool connections_enabled(const detail::SceneData& scene, const IntegratorSettings& settings);
/// The beam of a render's diffraction parameters (settings.diffraction).
ConnectionBeam connection_beam(const IntegratorSettings& settings);

class EdgeConnection {
  public:
    EdgeConnection();
    ~EdgeConnection();
    EdgeConnection(const EdgeConnection&) = delete;
    EdgeConnection& operator=(const EdgeConnection&) = delete;

    /// Lists the entries for reference point x0 (world, m): one shadow ray
    /// per light, two per edge whose stationary point lies on it, counted
    /// in `counters`. `skip_seen_lights` false keeps the lights x0 sees
    /// (for tests of the density, which does not depend on the choice).
    /// `pairs`: also the second-order entries (up to three shadow rays per
    /// pair of edges whose stationary path lies on both).
    void prepare(const detail::SceneData& scene, const ConnectionBeam& beam, const vec3& x0,
                 RayCounters& counters, bool skip_seen_lights = true, bool pairs = false);
    bool empty() const { return entries_.empty(); }
    /// Whether prepare() found its point seeing a light (with
    /// skip_seen_lights; such lights get no entries).
    bool sees_a_light() const { return sees_a_light_; }
    /// Whether prepare() found its point inside a closed solid (its ray
    /// to a light meets the back of a face, and so do two of three more;
    /// with skip_seen_lights): it then lists no entries for that light.
    bool inside() const { return inside_; }
    std::size_t size() const { return entries_.size(); }

    /// Places every entry at a sample's point x (world, m): its Keller
    /// point and Cauchy there, for the sample() and pdf() calls at x that
    /// follow (a cell's sample asks the density twice).
    void set_point(const detail::SceneData& scene, const vec3& x);
    /// A direction at the point from three uniform numbers; false if the
    /// chosen entry has no placement there. `pdf` is pdf(w).
    bool sample(double u_entry, glm::dvec2 u, vec3& w, float& pdf) const;
    /// The proposal's density per unit solid angle of direction w (unit) at
    /// the point.
    float pdf(const vec3& w) const;
    /// Whether some entry has a placement at the point (else sample() always
    /// fails and pdf() is 0).
    bool placed() const;

    /// Whether some entry is a pair's (second order).
    bool has_pairs() const { return pairs_ > 0; }
    std::size_t pairs() const { return pairs_; }
    /// Fills `out` with the relays of a lobe whose beam point is `p` (world,
    /// m): a first-order entry for the second edge of every pair entry
    /// whose first edge passes within `reach` (m) of p, with the pair's
    /// probability (renormalised). `out` is empty when there is none; call
    /// out.set_point at the lobe's exit point before sampling it.
    /// `d`: the lobe's beam direction (unit): a relay's draws along its edge
    /// aim where the direction from the exit point lies on the first lobe's
    /// cone (omega . u1 = d . u1, u1 the pair's first edge), and they stay
    /// between the edge and the exit point in depth.
    void relays(const vec3& p, double reach, const vec3& d, EdgeConnection& out) const;
    /// Of a relays() result: the point just off the second edge of its most
    /// probable pair, at the pair's stationary point (world, m), at which
    /// the lobe's exit point is aimed.
    vec3 relay_target() const { return vec3(target_); }

  private:
    static constexpr std::uint32_t kNoEdge = 0xffffffffu;
    struct Entry {
        std::uint32_t edge = 0, light = 0;
        std::uint8_t face = 0;
        double probability = 0;
        /// A pair's: its second edge and the face it is met on (kNoEdge:
        /// first order), and the point just off it at the pair's stationary
        /// point (world, m), the first hop's source.
        std::uint32_t via = kNoEdge;
        std::uint8_t via_face = 0;
        glm::dvec3 source{0.0};
        /// A relay's: the pair's first edge, whose lobe's cone it aims at.
        std::uint32_t cone_edge = kNoEdge;
    };
    /// Appends light `light`'s pair entries (their weights w as
    /// probabilities, for prepare() to normalise); returns the sum of w.
    double add_pairs(const detail::SceneData& scene, std::size_t light, RayCounters& counters);
    /// Entries' probabilities to sum 1, and their cdf.
    void normalise();
    struct Placed;  // an entry's placement at the point (edge_connection.cpp)
    std::vector<Entry> entries_;
    std::vector<double> cdf_;
    ConnectionBeam beam_;
    std::vector<Placed> placed_;  // by entry, at point_
    glm::dvec3 point_{0.0};
    std::size_t pairs_ = 0;
    glm::dvec3 target_{0.0};                               // relay_target()
    glm::dvec3 beam_dir_{0.0};                             // a relay's first lobe's beam direction
    const std::vector<DiffractingEdge>* edges_ = nullptr;  // the scene's, from prepare()
    bool sees_a_light_ = false;
    bool inside_ = false;
};

}  // namespace fsdiff
