// scene_report_text: the report of fsdiff/inspect.h as `fsdiff inspect`
// prints it.
#include <cmath>
#include <cstdio>

#include "fsdiff/inspect.h"
#include "fsdiff/units.h"

namespace fsdiff {

namespace {

/// The text report lists at most this many meshes, names or sensors per list.
constexpr std::size_t kMaxListed = 20;

std::string num(double v, int digits = 4) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

// "lobe width X rad = N pixels: visible" or "... is 1/N of a pixel: ...".
std::string verdict(double width, double resolution, const std::string& unit) {
    const double ratio = width / resolution;
    if (ratio >= 1.0) {
        const std::string n = num(ratio, 3);
        return "lobe width " + num(width) + " rad = " + n + " " + unit + (n == "1" ? "" : "s") +
               ": visible";
    }
    const std::string head =
        "lobe width " + num(width) + " rad is 1/" + num(1.0 / ratio, 3) + " of a " + unit + ": ";
    // A map in dB shows the lobe's faint tails in geometric shadows, which
    // the width of its peak says nothing about.
    if (unit == "cell")
        return head +
               "the lobe's peak is not resolved, but diffraction still carries power "
               "into geometric shadows (keep it for shadowed cells)";
    return head + "diffraction changes nothing visible here; consider --no-diffraction";
}

template <typename T, typename F>
void list_capped(std::string& out, const std::vector<T>& items, const std::string& what, F line) {
    for (std::size_t i = 0; i < items.size() && i < kMaxListed; ++i)
        out += line(items[i]) + "\n";
    if (items.size() > kMaxListed)
        out += "... and " + std::to_string(items.size() - kMaxListed) + " more " + what + "\n";
}

std::string edge_summary(const EdgeCounts& e) {
    return std::to_string(e.welded_vertices) + " welded vertices, " + std::to_string(e.edges) +
           " edges, " + std::to_string(e.boundary) + " boundary, " +
           std::to_string(e.non_manifold) + " non-manifold, " + std::to_string(e.feature) +
           " feature, " + std::to_string(e.inconsistent) + " inconsistent winding";
}

std::string camera_line(const CameraReport& c) {
    std::string s = "camera '" + c.name + "'" +
                    (c.is_default ? " (none in the file: render frames the scene)" : "") + ": ";
    s += c.orthographic ? "orthographic, ymag " + num(c.ymag_m) + " m"
                        : "perspective, yfov " + num(c.yfov_rad) + " rad";
    if (c.height == 0)
        return s + ", " + std::to_string(c.width) +
               " wide: its aspect ratio gives no valid height (render needs --resolution)";
    s += ", " + std::to_string(c.width) + "x" + std::to_string(c.height) + " pixels (" +
         c.resolution_source + "), pixel " + num(c.pixel) + (c.orthographic ? " m" : " rad");
    return s;
}

std::string plane_line(const IrradiancePlaneDesc& p) {
    return "irradiance plane '" + p.name + "': " + num(p.size[0]) + " x " + num(p.size[1]) +
           " m, " + std::to_string(p.cells[0]) + "x" + std::to_string(p.cells[1]) + " cells (" +
           num(p.size[0] / p.cells[0]) + " x " + num(p.size[1] / p.cells[1]) + " m each), " +
           (p.hemisphere ? "planar irradiance (front hemisphere)"
                         : "scalar irradiance (whole sphere)");
}

std::string sensor_line(const SensorCheck& s, const LobeWidthEstimate& lobe) {
    std::string line = "visibility of " + s.kind + " '" + s.name + "': ";
    if (!std::isfinite(s.resolution_rad))
        return line + "unknown (" + s.unknown_reason + ")";
    if (std::isfinite(s.element_m))
        line += s.unit + " " + num(s.element_m) + " m at " + num(s.distance_m) +
                " m from the diffracting geometry = " + num(s.resolution_rad) + " rad; ";
    else
        line += s.unit + " " + num(s.resolution_rad) + " rad; ";
    if (lobe.candidate_edges == 0)
        return line +
               "no silhouette-candidate edge, no lobe: diffraction changes nothing visible here; "
               "consider --no-diffraction";
    return line + verdict(lobe.width_median_rad, s.resolution_rad, s.unit) + " (" +
           num(lobe.width_shortest_rad / s.resolution_rad, 3) + " " + s.unit +
           "s at the shortest candidate edge, " +
           num(lobe.width_longest_rad / s.resolution_rad, 3) + " at the longest)";
}

}  // namespace

std::string scene_report_text(const SceneReport& r) {
    std::string out;
    const auto line = [&](const std::string& key, const std::string& value) {
        out += key + ": " + value + "\n";
    };
    const SceneSummary& s = r.summary;
    line("scene", r.scene);
    line("meshes", std::to_string(s.meshes));
    line("triangles", std::to_string(s.triangles));
    line("degenerate triangles skipped", std::to_string(s.degenerate_skipped));
    line("welded vertices", std::to_string(r.edges.welded_vertices));
    line("edges", std::to_string(r.edges.edges));
    line("boundary edges", std::to_string(r.edges.boundary));
    line("non-manifold edges", std::to_string(r.edges.non_manifold));
    line("feature edges", std::to_string(r.edges.feature));
    line("inconsistent-winding edges", std::to_string(r.edges.inconsistent));
    line("materials", std::to_string(r.materials));
    line("point lights", std::to_string(s.point_lights));
    line("spot lights", std::to_string(s.spot_lights));
    line("directional lights", std::to_string(s.directional_lights));
    line("emissive triangles", std::to_string(s.emissive_triangles));
    line("cameras", std::to_string(s.cameras.size()));
    list_capped(out, r.cameras, "cameras", camera_line);
    line("irradiance planes", std::to_string(r.planes.size()));
    list_capped(out, r.planes, "irradiance planes", plane_line);

    const DiffractionReport& d = r.diffraction;
    line("diffraction", (d.enabled ? "on (" : "off (") + d.reason + ")");
    if (!d.enabled)
        return out;
    std::string names;
    for (std::size_t i = 0; i < d.materials.size() && i < kMaxListed; ++i)
        names += (i ? ", " : "") + d.materials[i];
    if (d.materials.size() > kMaxListed)
        names += ", ... and " + std::to_string(d.materials.size() - kMaxListed) + " more";
    line("diffracting materials", names);
    line("wavelength",
         num(d.wavelength_m, 6) + " m (" + num(frequency_of_wavelength(d.wavelength_m), 6) +
             " Hz, " +
             (d.wavelength_from_scene ? "from the scene)"
                                      : "the " + num(kDefaultWavelength_m * 1e9) +
                                            " nm default: the scene sets no wavelength)"));
    line("beam sigma", num(d.sigma_m) + " m (" + num(d.sigma_m / d.wavelength_m) + " wavelengths)");
    line("footprint radius R_f",
         num(d.footprint_radius_m) + " m (" + num(d.footprint_sigmas) + " sigma)");
    line("far-field distance",
         num(d.far_field_m) + " m (" + num(d.far_field_m / d.wavelength_m) + " wavelengths)");
    line("max diffractions per path", std::to_string(d.max_diffractions));
    list_capped(out, d.meshes, "diffracting meshes", [](const MeshReport& m) {
        return "diffracting mesh '" + m.name + "': " + std::to_string(m.triangles) +
               " triangles, " + edge_summary(m.edges);
    });
    const LobeWidthEstimate& e = d.lobe;
    line("silhouette-candidate edges", std::to_string(e.candidate_edges));
    if (e.candidate_edges > 0) {
        line("candidate edge length", "shortest " + num(e.e_min_m) + " m, median " +
                                          num(e.e_median_m) + " m, longest " + num(e.e_max_m) +
                                          " m");
        line("lobe width " + num(kLobeWidthFactor) +
                 " lambda / min(e, 2 R_f = " + num(e.max_effective_m) + " m)",
             "median edge " + num(e.width_median_rad) + " rad, shortest edge " +
                 num(e.width_shortest_rad) + " rad, longest edge " + num(e.width_longest_rad) +
                 " rad");
    }
    list_capped(out, d.sensors, "sensors",
                [&](const SensorCheck& sc) { return sensor_line(sc, e); });
    return out;
}

}  // namespace fsdiff
