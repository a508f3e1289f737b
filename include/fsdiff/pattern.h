// The free-space diffraction lobe of one beam through a loaded scene, as
// `fsdiff pattern` shows it (README.md): the lobe's g_xi on a grid of
// directions, its frame and powers, its edge pieces, the integral of g_xi
// over the disk of directions, draws from its sampler, and all of that as
// JSON.
//
// The obstacle is every triangle of the scene (all meshes, diffracting or
// not) within R_f = 3 sigma of the beam's axis segment p + s d, |s| <= 3 R_f
// (the footprint capsule of the renderer's query, found through the
// scene's BVH with exact distances); welded neighbours decide which edges
// are silhouettes (docs/DIFFRACTION.md).
//
// Measure and units. Directions are xi = (omega.t, omega.b), the direction
// cosines of the outgoing direction omega in the lobe frame (t, b, d), d
// the beam direction; g_xi = |psi_hat(xi)|^2 / P_A per unit xi-area
// (dimensionless, the 0th order removed), 0 for |xi| >= 1. P_A (the power
// intercepted, unit-power beam), P0_hat, D = (P_A - P0_hat) / P_A and
// Q = (P_A - P0_hat) / sum_j P_j are dimensionless. Lengths in metres,
// world coordinates.
#pragma once

#include <array>
#include <atomic>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fsdiff/image.h"
#include "fsdiff/preview.h"
#include "fsdiff/scene.h"

namespace fsdiff {

/// A Gaussian beam: its point, direction of travel and width.
struct PatternBeam {
    std::array<double, 3> point_m{0, 0, 0};  ///< the beam point p, world, m
    /// The direction of travel, world, unit length (unit_direction below).
    std::array<double, 3> direction{0, 0, 1};
    double wavelength_m = kDefaultWavelength_m;
    /// Standard deviation of the beam's intensity profile, m.
    double sigma_m = DiffractionParameters::kDefaultSigmaWavelengths * kDefaultWavelength_m;
};

/// v / |v|; none when |v| is 0 or not finite.
std::optional<std::array<double, 3>> unit_direction(const std::array<double, 3>& v);

/// Whether the aperture's arithmetic can represent a beam: sigma > 0, and
/// sigma, 4 sigma (the footprint radius 3 sigma and its margin) and
/// k = 2 pi / lambda finite. Pattern refuses any other beam.
bool beam_is_representable(double wavelength_m, double sigma_m);

/// The grid's default half-width for a beam sigma = S lambda: min(1, 5 / S)
/// (0.2 at S = 25, about 30 times the beam's own spread 1 / (k sigma)).
double default_pattern_extent(double sigma_wavelengths);

/// Centre of pixel (i, j) of the N x N grid over xi in [-E, E]^2: i runs
/// along t, j downwards along b (row 0 is xi_y = +E, as an image's top row):
/// xi = (-E + (i + 1/2) 2E/N, E - (j + 1/2) 2E/N).
inline std::array<double, 2> pattern_pixel_xi(int i, int j, double extent, int res) {
    const double step = 2.0 * extent / res;
    return {-extent + (i + 0.5) * step, extent - (j + 0.5) * step};
}

/// One silhouette (or crease) piece of the lobe's aperture, in frame
/// coordinates (the plane orthogonal to d through p).
struct PatternEdge {
    std::array<double, 2> v_m{0, 0};  ///< midpoint, m
    std::array<double, 2> e_m{0, 0};  ///< edge vector, m; the outward normal is (e_y, -e_x) / |e|
    /// Beam amplitudes at v -/+ e/2, m^-1.
    std::complex<double> a = 0, b = 0;
    std::optional<double> power;        ///< P_j; none when no edge of the lobe carries power
    double mask_length_m = 0;           ///< length of the geometric edge the piece was cut from
    double z_m = 0;                     ///< depth of the midpoint along d
    std::array<double, 2> slope{0, 0};  ///< the face's depth gradient dz/dq, dimensionless
};

/// The integral of g_xi over the unit disk |xi| < 1 by adaptive cubature:
/// the true diffracted fraction that D estimates, and what the mean weight
/// of the lobe's samples converges to. In polar coordinates with radius
/// r = r0 sinh(u), u uniform, r0 = 1 / (k sigma), each cell carrying a
/// 3 x 3 Gauss-Legendre rule and the same rule on its four quarters;
/// starting from 16 x 32 cells, the cells of largest error are split until
/// the summed error is below 1e-3 of the value or about 1e6 evaluations
/// are spent. Deterministic for any number of threads.
struct DiskIntegral {
    double value = 0;             ///< int_{|xi|<1} g_xi d^2xi, dimensionless
    double error_estimate = 0;    ///< sum over cells of |fine - coarse rule|: an upper estimate
    std::size_t evaluations = 0;  ///< lobe evaluations used
    std::size_t cells = 0;        ///< cells of the final subdivision
};

/// A draw from the lobe's sampler.
struct PatternSample {
    std::array<double, 2> xi{0, 0};  ///< direction cosines in the lobe frame
    /// eval / pdf at xi (0 for |xi| >= 1): the Monte Carlo weight a renderer uses.
    double weight = 0;
};

/// What the JSON of a pattern records besides the lobe itself.
struct PatternJsonInfo {
    std::string scene;  ///< the scene's name as the caller gave it
    double extent = 0;  ///< the grid written: xi in [-extent, extent]^2, res x res
    int res = 0;
    double peak_g = 0;  ///< its largest pixel
    std::optional<DiskIntegral> integral;
    std::optional<DbRange> preview_db_range;  ///< the preview's range, if one was written
    std::uint64_t samples = 0, seed = 0;      ///< the samples drawn, if any
};

class Pattern {
  public:
    /// Gathers the footprint of `beam` in `scene` and builds its lobe.
    /// Throws fsdiff::Error (Usage) for a beam that is not representable.
    /// Does not keep a reference to the scene.
    Pattern(const Scene& scene, const PatternBeam& beam);
    ~Pattern();
    Pattern(Pattern&&) noexcept;
    Pattern& operator=(Pattern&&) noexcept;

    const PatternBeam& beam() const;
    /// True when no silhouette edge lies in the footprint: g_xi = 0, D = 0.
    bool empty() const;
    double footprint_radius_m() const;        ///< R_f = 3 sigma
    std::size_t footprint_triangles() const;  ///< triangles gathered

    /// The lobe frame (t, b, d), world unit vectors; d = beam().direction
    /// renormalised.
    std::array<double, 3> t() const;
    std::array<double, 3> b() const;
    std::array<double, 3> d() const;

    double k_rad_per_m() const;         ///< k = 2 pi / lambda
    double intercepted_power() const;   ///< P_A
    double zeroth_order_power() const;  ///< P0_hat
    double diffracted_ratio() const;    ///< D
    double quality() const;             ///< Q
    std::complex<double> psi0() const;  ///< psi(0), dimensionless
    std::vector<PatternEdge> edges() const;

    /// g_xi(xi).
    double eval(std::array<double, 2> xi) const;
    /// g_xi at every pixel centre of the res x res grid over [-extent,
    /// extent]^2 (pattern_pixel_xi), one float channel "Y", with the EXR
    /// metadata of `fsdiff pattern` (the software, `scene_name`, the
    /// quantity, the beam, the frame, D). extent in (0, 1], res >= 1.
    Image image(double extent, int res, const std::string& scene_name) const;
    DiskIntegral integrate_over_disk() const;

    /// The --json object of `fsdiff pattern` (keys in README.md), indented
    /// by 2, with a final newline.
    std::string json(const PatternJsonInfo& info) const;

  private:
    friend class PatternSampler;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Draws from a pattern's sampler with one PCG32 stream of `seed` (a stream
/// of its own, distinct from any render's): the same seed gives the same
/// samples. The pattern's lobe must outlive the sampler (moving the
/// Pattern is fine: the sampler holds its lobe, not the handle).
class PatternSampler {
  public:
    PatternSampler(const Pattern& pattern, std::uint64_t seed);
    ~PatternSampler();
    PatternSample next();

  private:
    struct State;
    const Pattern::Impl* pattern_;
    std::unique_ptr<State> state_;
};

/// Writes `count` draws of PatternSampler(pattern, seed) to `file` as CSV:
/// a header "xi_x,xi_y,weight", then one row each, every number with 17
/// significant digits. Throws fsdiff::Error (Runtime) "FORMAT_NAME: cannot
/// write", or fsdiff::Cancelled when *cancel becomes true (checked every
/// 65536 rows; the file is then incomplete).
void write_samples_csv(const Pattern& pattern, std::uint64_t count, std::uint64_t seed,
                       const std::string& format_name, const std::string& file,
                       const std::atomic<bool>* cancel = nullptr);

}  // namespace fsdiff
