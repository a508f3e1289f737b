#include "fsdiff/pattern.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/disk_integral.h"
#include "analysis/pattern_footprint.h"
#include "core/rng.h"
#include "diffraction/lobe.h"
#include "fsdiff/error.h"
#include "fsdiff/version.h"
#include "geometry/footprint_query.h"
#include "render/scene_data.h"

namespace fsdiff {

namespace {

glm::dvec3 to_glm(const std::array<double, 3>& v) {
    return {v[0], v[1], v[2]};
}
std::array<double, 3> to_array(const glm::dvec3& v) {
    return {v.x, v.y, v.z};
}
std::array<double, 2> to_array(const glm::dvec2& v) {
    return {v.x, v.y};
}

std::string format_vec(const glm::dvec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
    return buf;
}

std::string format_number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

diffraction::Lobe lobe_of_beam(const detail::SceneData& scene, const PatternBeam& beam,
                               std::size_t& footprint_triangles) {
    if (!beam_is_representable(beam.wavelength_m, beam.sigma_m))
        throw Error(Error::Kind::Usage,
                    "pattern: expected a beam with finite k and sigma > 0, got "
                    "wavelength " +
                        format_number(beam.wavelength_m) + " m, sigma " +
                        format_number(beam.sigma_m) + " m");
    const double length =
        std::sqrt(beam.direction[0] * beam.direction[0] + beam.direction[1] * beam.direction[1] +
                  beam.direction[2] * beam.direction[2]);
    if (!(std::abs(length - 1.0) <= 1e-9))
        throw Error(Error::Kind::Usage,
                    "pattern: expected a unit beam direction (unit_direction() makes one), got "
                    "one of length " +
                        format_number(length));
    const diffraction::ApertureSettings settings;
    diffraction::Beam b;
    b.p = to_glm(beam.point_m);
    b.d = to_glm(beam.direction);
    b.wavelength_m = beam.wavelength_m;
    b.sigma_m = beam.sigma_m;
    const double radius = settings.footprint_sigmas * beam.sigma_m;
    const std::vector<diffraction::FootprintTriangle> triangles =
        analysis::gather_pattern_footprint(scene, b.p, b.d, radius, kFootprintDepthRadii * radius);
    footprint_triangles = triangles.size();
    return diffraction::Lobe(diffraction::build_aperture(triangles, b, settings));
}

}  // namespace

struct Pattern::Impl {
    PatternBeam beam;
    std::size_t footprint_triangles = 0;
    diffraction::Lobe lobe;
    Impl(const detail::SceneData& scene, const PatternBeam& b)
        : beam(b), lobe(lobe_of_beam(scene, b, footprint_triangles)) {}
};

std::optional<std::array<double, 3>> unit_direction(const std::array<double, 3>& v) {
    const glm::dvec3 d = to_glm(v);
    const double length = glm::length(d);
    if (!(length > 0.0) || !std::isfinite(length))
        return std::nullopt;
    return to_array(d / length);
}

bool beam_is_representable(double wavelength_m, double sigma_m) {
    diffraction::Beam beam;
    beam.wavelength_m = wavelength_m;
    return std::isfinite(sigma_m * 4.0) && sigma_m > 0.0 && std::isfinite(beam.k());
}

double default_pattern_extent(double sigma_wavelengths) {
    return std::min(1.0, 5.0 / sigma_wavelengths);
}

Pattern::Pattern(const Scene& scene, const PatternBeam& beam)
    : impl_(std::make_unique<Impl>(scene.data(), beam)) {}
Pattern::~Pattern() = default;
Pattern::Pattern(Pattern&&) noexcept = default;
Pattern& Pattern::operator=(Pattern&&) noexcept = default;

const PatternBeam& Pattern::beam() const {
    return impl_->beam;
}
bool Pattern::empty() const {
    return impl_->lobe.empty();
}
double Pattern::footprint_radius_m() const {
    return impl_->lobe.aperture().footprint_radius;
}
std::size_t Pattern::footprint_triangles() const {
    return impl_->footprint_triangles;
}
std::array<double, 3> Pattern::t() const {
    return to_array(impl_->lobe.aperture().t);
}
std::array<double, 3> Pattern::b() const {
    return to_array(impl_->lobe.aperture().b);
}
std::array<double, 3> Pattern::d() const {
    return to_array(impl_->lobe.aperture().d);
}
double Pattern::k_rad_per_m() const {
    return impl_->lobe.aperture().k;
}
double Pattern::intercepted_power() const {
    return impl_->lobe.intercepted_power();
}
double Pattern::zeroth_order_power() const {
    return impl_->lobe.zeroth_order_power();
}
double Pattern::diffracted_ratio() const {
    return impl_->lobe.diffracted_ratio();
}
double Pattern::quality() const {
    return impl_->lobe.quality();
}
std::complex<double> Pattern::psi0() const {
    return impl_->lobe.aperture().psi0;
}

std::vector<PatternEdge> Pattern::edges() const {
    const std::vector<diffraction::EdgePiece>& pieces = impl_->lobe.aperture().edges;
    const std::vector<double>& powers = impl_->lobe.edge_powers();
    std::vector<PatternEdge> out;
    out.reserve(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const diffraction::EdgePiece& e = pieces[i];
        PatternEdge edge;
        edge.v_m = to_array(e.v);
        edge.e_m = to_array(e.e);
        edge.a = e.a;
        edge.b = e.b;
        if (i < powers.size())  // empty for a lobe whose edges carry no power at all
            edge.power = powers[i];
        edge.mask_length_m = e.mask_length;
        edge.z_m = e.z;
        edge.slope = to_array(e.g);
        out.push_back(edge);
    }
    return out;
}

double Pattern::eval(std::array<double, 2> xi) const {
    return impl_->lobe.eval({xi[0], xi[1]});
}

Image Pattern::image(double extent, int res, const std::string& scene_name) const {
    if (!(extent > 0.0 && extent <= 1.0) || res < 1)
        throw Error(Error::Kind::Usage,
                    "pattern image: expected extent in (0, 1] and res >= 1, got " +
                        format_number(extent) + " and " + std::to_string(res));
    const diffraction::Lobe& lobe = impl_->lobe;
    Image image;
    image.width = image.height = res;
    image.channel_names = {"Y"};
    image.pixels.assign(static_cast<std::size_t>(res) * res, 0.0f);
    if (!lobe.empty())
        tbb::parallel_for(0, res, [&](int j) {
            for (int i = 0; i < res; ++i)
                image.at(i, j, 0) = static_cast<float>(eval(pattern_pixel_xi(i, j, extent, res)));
        });
    const diffraction::Aperture& a = lobe.aperture();
    image.metadata = {
        {"Software", std::string("fsdiff ") + version_string()},
        {"fsdiff:scene", scene_name},
        {"fsdiff:quantity", "g_xi = |psi_hat(xi)|^2 / P_A per unit xi-area (dimensionless)"},
        {"fsdiff:point_m", format_vec(to_glm(impl_->beam.point_m))},
        {"fsdiff:dir", format_vec(to_glm(impl_->beam.direction))},
        {"fsdiff:t", format_vec(a.t)},
        {"fsdiff:b", format_vec(a.b)},
        {"fsdiff:wavelength_m", format_number(impl_->beam.wavelength_m)},
        {"fsdiff:sigma_m", format_number(impl_->beam.sigma_m)},
        {"fsdiff:extent", format_number(extent)},
        {"fsdiff:D", format_number(lobe.diffracted_ratio())},
    };
    return image;
}

DiskIntegral Pattern::integrate_over_disk() const {
    return analysis::integrate_over_disk(impl_->lobe);
}

struct PatternSampler::State {
    Rng rng;
};

PatternSampler::PatternSampler(const Pattern& pattern, std::uint64_t seed)
    : pattern_(pattern.impl_.get()),
      state_(std::make_unique<State>(State{Rng(seed, 0x5a4d9e1f0b3c2a17ull)})) {
    if (!pattern_)
        throw Error(Error::Kind::Usage, "PatternSampler: the pattern was moved from");
}
PatternSampler::~PatternSampler() = default;

PatternSample PatternSampler::next() {
    Rng& rng = state_->rng;
    const double u_select = rng.uniform_double();
    const double u0 = rng.uniform_double(), u1 = rng.uniform_double();
    const diffraction::LobeSample s = pattern_->lobe.sample(u_select, {u0, u1});
    return {{s.xi.x, s.xi.y}, s.weight};
}

void write_samples_csv(const Pattern& pattern, std::uint64_t count, std::uint64_t seed,
                       const std::string& format_name, const std::string& file,
                       const std::atomic<bool>* cancel) {
    std::FILE* f = std::fopen(file.c_str(), "w");
    if (!f)
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
    PatternSampler sampler(pattern, seed);
    bool ok = std::fputs("xi_x,xi_y,weight\n", f) >= 0;
    for (std::uint64_t i = 0; i < count && ok; ++i) {
        if (i % 65536 == 0 && cancel && cancel->load()) {
            std::fclose(f);
            throw Cancelled();
        }
        const PatternSample s = sampler.next();
        ok = std::fprintf(f, "%.17g,%.17g,%.17g\n", s.xi[0], s.xi[1], s.weight) > 0;
    }
    ok = std::fclose(f) == 0 && ok;
    if (!ok)
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
}

}  // namespace fsdiff
