#include "cli/lobe_report.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "fsdiff/units.h"
#include "fsdiff/version.h"

namespace fsdiff::cli {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

nlohmann::json vec(const glm::dvec3& v) {
    return {v.x, v.y, v.z};
}
nlohmann::json vec(const glm::dvec2& v) {
    return {v.x, v.y};
}
nlohmann::json complex(const diffraction::cdouble& c) {
    return {c.real(), c.imag()};
}

}  // namespace

glm::dvec2 pixel_xi(int i, int j, double extent, int res) {
    const double step = 2.0 * extent / res;
    return {-extent + (i + 0.5) * step, extent - (j + 0.5) * step};
}

Image lobe_image(const diffraction::Lobe& lobe, double extent, int res) {
    Image image;
    image.width = image.height = res;
    image.channel_names = {"Y"};
    image.pixels.assign(static_cast<std::size_t>(res) * res, 0.0f);
    if (lobe.empty())
        return image;
    tbb::parallel_for(0, res, [&](int j) {
        for (int i = 0; i < res; ++i)
            image.at(i, j, 0) = static_cast<float>(lobe.eval(pixel_xi(i, j, extent, res)));
    });
    return image;
}

nlohmann::ordered_json lobe_json(const diffraction::Lobe& lobe, const PatternMeta& meta) {
    const diffraction::Aperture& a = lobe.aperture();
    nlohmann::ordered_json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = meta.scene;
    j["point"] = vec(meta.point);
    j["t"] = vec(a.t);
    j["b"] = vec(a.b);
    j["d"] = vec(a.d);
    j["wavelength_m"] = meta.wavelength_m;
    j["frequency_hz"] = frequency_of_wavelength(meta.wavelength_m);
    j["k_rad_per_m"] = kTwoPi / meta.wavelength_m;
    j["sigma_m"] = meta.sigma_m;
    j["sigma_wavelengths"] = meta.sigma_m / meta.wavelength_m;
    j["footprint_radius_m"] = a.footprint_radius;
    j["footprint_triangles"] = meta.footprint_triangles;
    j["P_A"] = lobe.intercepted_power();
    j["P0_hat"] = lobe.zeroth_order_power();
    j["D"] = lobe.diffracted_ratio();
    j["Q"] = lobe.quality();
    j["psi0"] = complex(a.psi0);
    if (meta.integral) {
        j["integral_g"] = meta.integral->value;
        j["integral_g_error"] = meta.integral->error_estimate;
        j["integral_g_evaluations"] = meta.integral->evaluations;
    }
    j["extent"] = meta.extent;
    j["res"] = meta.res;
    j["peak_g"] = meta.peak_g;
    if (meta.preview_db_range)
        j["preview_db_range"] = {meta.preview_db_range->first, meta.preview_db_range->second};
    j["samples"] = meta.samples;
    j["seed"] = meta.seed;
    j["edge_count"] = a.edges.size();
    nlohmann::ordered_json edges = nlohmann::ordered_json::array();
    const std::vector<double>& powers = lobe.edge_powers();
    for (std::size_t i = 0; i < a.edges.size(); ++i) {
        const diffraction::EdgePiece& e = a.edges[i];
        nlohmann::ordered_json edge;
        edge["v"] = vec(e.v);
        edge["e"] = vec(e.e);
        edge["a"] = complex(e.a);
        edge["b"] = complex(e.b);
        // Empty for a lobe whose edges carry no power at all.
        if (i < powers.size())
            edge["power"] = powers[i];
        edge["mask_length_m"] = e.mask_length;
        edge["z_m"] = e.z;
        edge["slope"] = vec(e.g);
        edges.push_back(edge);
    }
    j["edges"] = edges;
    return j;
}

}  // namespace fsdiff::cli
