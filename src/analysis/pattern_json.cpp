// Pattern::json: the --json object of `fsdiff pattern` (keys in README.md).
#include <nlohmann/json.hpp>

#include "fsdiff/pattern.h"
#include "fsdiff/units.h"
#include "fsdiff/version.h"

namespace fsdiff {

namespace {

using Json = nlohmann::ordered_json;

template <std::size_t N>
Json vec(const std::array<double, N>& v) {
    Json j = Json::array();
    for (const double x : v)
        j.push_back(x);
    return j;
}
Json complex(const std::complex<double>& c) {
    return {c.real(), c.imag()};
}

Json edge_json(const PatternEdge& e) {
    Json j;
    j["v"] = vec(e.v_m);
    j["e"] = vec(e.e_m);
    j["a"] = complex(e.a);
    j["b"] = complex(e.b);
    if (e.power)
        j["power"] = *e.power;
    j["mask_length_m"] = e.mask_length_m;
    j["z_m"] = e.z_m;
    j["slope"] = vec(e.slope);
    return j;
}

}  // namespace

std::string Pattern::json(const PatternJsonInfo& info) const {
    const PatternBeam& beam = this->beam();
    Json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = info.scene;
    j["point"] = vec(beam.point_m);
    j["t"] = vec(t());
    j["b"] = vec(b());
    j["d"] = vec(d());
    j["wavelength_m"] = beam.wavelength_m;
    j["frequency_hz"] = frequency_of_wavelength(beam.wavelength_m);
    j["k_rad_per_m"] = k_rad_per_m();
    j["sigma_m"] = beam.sigma_m;
    j["sigma_wavelengths"] = beam.sigma_m / beam.wavelength_m;
    j["footprint_radius_m"] = footprint_radius_m();
    j["footprint_triangles"] = footprint_triangles();
    j["P_A"] = intercepted_power();
    j["P0_hat"] = zeroth_order_power();
    j["D"] = diffracted_ratio();
    j["Q"] = quality();
    j["psi0"] = complex(psi0());
    if (info.integral) {
        j["integral_g"] = info.integral->value;
        j["integral_g_error"] = info.integral->error_estimate;
        j["integral_g_evaluations"] = info.integral->evaluations;
    }
    j["extent"] = info.extent;
    j["res"] = info.res;
    j["peak_g"] = info.peak_g;
    if (info.preview_db_range)
        j["preview_db_range"] = {info.preview_db_range->lo, info.preview_db_range->hi};
    j["samples"] = info.samples;
    j["seed"] = info.seed;
    const std::vector<PatternEdge> pieces = edges();
    j["edge_count"] = pieces.size();
    Json list = Json::array();
    for (const PatternEdge& e : pieces)
        list.push_back(edge_json(e));
    j["edges"] = list;
    return j.dump(2) + "\n";
}

}  // namespace fsdiff
