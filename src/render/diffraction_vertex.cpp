#include "render/diffraction_vertex.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/phase_clock.h"
#include "fsdiff/error.h"

namespace fsdiff {

namespace {

void require(bool ok, const char* name, const std::string& expected, double value) {
    if (ok)
        return;
    char got[32];  // all digits: 1e-9 is not "0.000000"
    std::snprintf(got, sizeof got, "%.17g", value);
    throw Error(Error::Kind::Usage, std::string("diffraction parameter ") + name + ": expected " +
                                        expected + ", got " + got);
}

}  // namespace

DiffractionConfig resolve_diffraction(const DiffractionParameters& p) {
    using P = DiffractionParameters;
    DiffractionConfig c;
    c.wavelength_m = p.wavelength_m.value_or(kDefaultWavelength_m);
    const double sigma_wavelengths = p.sigma_wavelengths.value_or(P::kDefaultSigmaWavelengths);
    c.aperture.footprint_sigmas = p.footprint_sigmas.value_or(P::kDefaultFootprintSigmas);
    c.aperture.max_edge_over_sigma = p.max_edge_over_sigma.value_or(P::kDefaultMaxEdgeOverSigma);
    c.aperture.max_subdivision_depth =
        p.max_subdivision_depth.value_or(P::kDefaultMaxSubdivisionDepth);
    const double far_field = p.far_field_wavelengths.value_or(P::kDefaultFarFieldWavelengths);
    c.max_diffractions = p.max_diffractions.value_or(P::kDefaultMaxDiffractions);

    require(wavelength_in_range(c.wavelength_m), "wavelength", "a length in (0, 1e6] m",
            c.wavelength_m);
    require(sigma_wavelengths > 0 && sigma_wavelengths <= P::kMaxSigmaWavelengths,
            "sigma_wavelengths", "a number in (0, 1e6]", sigma_wavelengths);
    require(c.aperture.footprint_sigmas > 0 && c.aperture.footprint_sigmas <= 100,
            "footprint_sigmas", "a number in (0, 100]", c.aperture.footprint_sigmas);
    require(c.aperture.max_edge_over_sigma > 0 && c.aperture.max_edge_over_sigma <= 100,
            "max_edge_over_sigma", "a number in (0, 100]", c.aperture.max_edge_over_sigma);
    require(c.aperture.max_subdivision_depth >= 0 && c.aperture.max_subdivision_depth <= 12,
            "max_subdivision_depth", "an integer in [0, 12]", c.aperture.max_subdivision_depth);
    require(std::isfinite(far_field) && far_field >= 0 && far_field <= 1e9, "far_field_wavelengths",
            "a number in [0, 1e9]", far_field);
    require(c.max_diffractions >= 0 && c.max_diffractions <= kMaxDepth, "max_diffractions",
            "an integer in [0, " + std::to_string(kMaxDepth) + "]", c.max_diffractions);
    c.sigma_m = sigma_wavelengths * c.wavelength_m;
    c.far_field_m = far_field * c.wavelength_m;
    return c;
}

void DiffractionCounters::add_to(DiffractionStats& s) const {
    s.footprint_queries += queries;
    s.footprint_skips += skips;
    s.lobes += lobes;
    s.lobe_edges += edges;
    s.quality_sum += quality_sum;
    s.diffracted += diffracted;
    s.no_exit_point += no_exit;
    s.relayed += relayed;
    s.query_seconds += query_seconds;
    s.build_seconds += build_seconds;
    s.eval_seconds += eval_seconds;
}

bool build_lobe(const FootprintQuery& query, const DiffractionConfig& config, const glm::dvec3& p,
                const glm::dvec3& d, diffraction::Lobe& lobe, DiffractionCounters& counters) {
    // One gather buffer per thread: its vectors keep their capacity.
    thread_local FootprintGather gather;
    const double radius = config.footprint_radius();
    double t0 = phase_seconds();
    ++counters.queries;
    const bool found = query.gather(p, d, radius, kFootprintDepthRadii * radius, gather);
    counters.query_seconds += phase_seconds() - t0;
    if (!found) {
        ++counters.skips;
        return false;
    }
    t0 = phase_seconds();
    diffraction::Beam beam;
    beam.p = p;
    beam.d = d;
    beam.wavelength_m = config.wavelength_m;
    beam.sigma_m = config.sigma_m;
    diffraction::Lobe built(diffraction::build_aperture(gather.triangles, beam, config.aperture),
                            config.lobe);
    counters.build_seconds += phase_seconds() - t0;
    // A lobe of creases alone (the footprint holds no outline of the
    // projected obstacle) has nowhere outside the obstacle to start from.
    if (built.empty() || !built.has_exit() || !(built.diffracted_ratio() > 0.0))
        return false;
    ++counters.lobes;
    counters.edges += built.aperture().edges.size();
    counters.quality_sum += built.quality();
    lobe = std::move(built);
    return true;
}

double lobe_choice_probability(double diffracted_ratio, double reflectance_hint) {
    const double d = std::clamp(diffracted_ratio, 0.0, 1.0);
    const double rho = std::clamp(reflectance_hint, 0.0, 1.0);
    const double sum = d + (1.0 - d) * rho;
    return sum > 0.0 ? d / sum : 0.0;
}

LobeChoice choose_lobe(const FootprintQuery& query, const DiffractionConfig& config,
                       const detail::Material& material, const vec3& p, const vec3& ng,
                       const vec3& o, const vec3& d, int diffractions, bool surface_only,
                       diffraction::Lobe& lobe, Rng& rng, DiffractionCounters& counters) {
    LobeChoice c;
    if (!material.diffraction || diffractions >= config.max_diffractions ||
        !(glm::dot(ng, d) < 0.0f) ||
        !(static_cast<double>(glm::length(p - o)) > config.far_field_m))
        return c;
    if (!build_lobe(query, config, glm::dvec3(p), glm::dvec3(d), lobe, counters))
        return c;
    c.exists = true;
    c.diffracted_ratio = std::clamp(lobe.diffracted_ratio(), 0.0, 1.0);
    if (surface_only)
        return c;
    c.probability =
        lobe_choice_probability(c.diffracted_ratio, static_cast<double>(material.reflectance_hint));
    c.taken = static_cast<double>(rng.uniform()) < c.probability;
    return c;
}

TargetedExit targeted_exit(const diffraction::Lobe& lobe, int exit_attempts, const vec3& target,
                           Rng& rng) {
    const double u_select = rng.uniform_double();
    const glm::dvec3 u(rng.uniform_double(), rng.uniform_double(), rng.uniform_double());
    const auto exit = lobe.sample_exit_point_toward(glm::dvec3(target), u_select, u);
    if (!exit)
        return {};
    return {vec3(exit->point), static_cast<float>(exit->weight * exit_attempts)};
}

LobeValue lobe_toward(const diffraction::Lobe& lobe, const glm::dvec3& w, double scale,
                      bool with_pdf) {
    const double cos_o = glm::dot(w, lobe.aperture().d);
    if (!(cos_o > 0.0))
        return {};
    const glm::dvec2 xi = lobe.to_xi(w);
    return {lobe.eval(xi) * cos_o * scale, with_pdf ? lobe.pdf(xi) * cos_o : 0.0};
}

bool sample_lobe_direction(const diffraction::Lobe& lobe, double scale, Rng& rng,
                           LobeContinuation& out) {
    const double u_select = static_cast<double>(rng.uniform());
    const glm::dvec2 u(rng.uniform(), rng.uniform());
    const diffraction::LobeSample s = lobe.sample(u_select, u);
    if (!(s.weight > 0.0))
        return false;
    const double cos_o = std::sqrt(std::max(0.0, 1.0 - glm::dot(s.xi, s.xi)));
    out.d = glm::normalize(vec3(lobe.to_world(s.xi)));
    out.throughput_factor = static_cast<float>(s.weight * scale);
    out.pdf = static_cast<float>(s.pdf * cos_o);
    return true;
}

}  // namespace fsdiff
