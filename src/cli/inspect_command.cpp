#include "cli/inspect_command.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "cli/output_paths.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "fsdiff/version.h"
#include "geometry/edge_adjacency.h"
#include "io/atomic_file.h"
#include "render/diffraction_vertex.h"
#include "render/scene_data.h"

namespace fsdiff::cli {

namespace {

using Json = nlohmann::ordered_json;

/// The lobe's angular width is about kLobeWidthFactor * lambda / e (S2.28).
constexpr double kLobeWidthFactor = 0.65;
/// The text report lists at most this many meshes, names or sensors per list.
constexpr std::size_t kMaxListed = 20;
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, int digits = 4) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string count_of(std::size_t n, const std::string& singular) {
    return std::to_string(n) + " " + singular + (n == 1 ? "" : "s");
}

Json number_or_null(double v) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}

struct EdgeCounts {
    std::size_t welded_vertices = 0, edges = 0, boundary = 0, non_manifold = 0, feature = 0,
                inconsistent = 0;
    void add(const EdgeAdjacency& a) {
        welded_vertices += a.welded_vertices;
        edges += a.edges;
        boundary += a.boundary_edges;
        non_manifold += a.non_manifold_edges;
        feature += a.feature_edges;
        inconsistent += a.inconsistent_edges;
    }
    void to_json(Json& j) const {
        j["welded_vertices"] = welded_vertices;
        j["edges"] = edges;
        j["boundary_edges"] = boundary;
        j["non_manifold_edges"] = non_manifold;
        j["feature_edges"] = feature;
        j["inconsistent_winding_edges"] = inconsistent;
    }
};

struct MeshReport {
    std::string name;
    std::size_t triangles = 0;
    EdgeCounts edges;
};

struct CameraReport {
    std::string name;
    bool is_default = false;  ///< the file has no camera: render frames the scene
    bool orthographic = false;
    double yfov_rad = 0, ymag_m = 0;
    int width = 0, height = 0;      ///< height 0: the camera's aspect gives no valid height
    std::string resolution_source;  ///< where width and height come from
    double pixel = kUnknown;        ///< rad (perspective: yfov / height) or m (orthographic)
    glm::dvec3 origin{0.0};
};

/// One sensor's angular resolution, against which the lobe's width is judged.
struct SensorCheck {
    std::string kind;  ///< "camera" or "irradiance plane"
    std::string name;
    std::string unit;              ///< "pixel" or "cell"
    double element_m = kUnknown;   ///< linear element size (orthographic pixel, cell), m
    double distance_m = kUnknown;  ///< from the sensor to the diffracting geometry's centre
    double resolution_rad = kUnknown;
    std::string unknown_reason;  ///< why resolution_rad is unknown
};

struct LobeEstimate {
    std::size_t candidate_edges = 0;
    double e_min = kUnknown, e_median = kUnknown, e_max = kUnknown;  ///< m
    double max_effective_m = 0;                                      ///< 2 R_f
    /// 0.65 lambda / min(e, 2 R_f), rad, for the median, shortest and longest edge.
    double width_median = kUnknown, width_shortest = kUnknown, width_longest = kUnknown;
};

struct DiffractionReport {
    bool enabled = false;
    std::string reason;
    DiffractionConfig config;
    bool wavelength_from_scene = false;
    std::vector<std::string> materials;  ///< names of the diffracting materials
    std::vector<MeshReport> meshes;      ///< the diffracting meshes
    LobeEstimate lobe;
    glm::dvec3 center{0.0};  ///< of the bounding box of the diffracting meshes, m
    std::vector<SensorCheck> sensors;
};

struct Report {
    std::string scene;
    SceneSummary summary;
    std::size_t materials = 0;
    EdgeCounts edges;
    std::vector<CameraReport> cameras;
    std::vector<IrradiancePlaneDesc> planes;
    DiffractionReport diffraction;
    std::vector<std::string> warnings;
};

glm::dvec3 to_double(const vec3& v) {
    return {v.x, v.y, v.z};
}

double median_of_sorted(const std::vector<double>& v) {
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The lengths of the distinct silhouette-candidate edges of mesh m (the
// edges the renderer's footprint query tests: boundary, non-manifold, or
// between faces that are not coplanar), each edge once.
void candidate_edge_lengths(const FootprintQuery& query, const Mesh& mesh, unsigned m,
                            std::vector<double>& lengths) {
    const EdgeAdjacency& adj = query.adjacency(m);
    // A non-manifold edge borders three or more triangles and has no single
    // neighbour to decide which of them counts it: dedupe by its endpoints.
    std::set<std::array<float, 6>> non_manifold;
    for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
        const std::uint8_t bits = query.candidate_edges(m, t);
        for (int i = 0; i < 3; ++i) {
            if (!((bits >> i) & 1u))
                continue;
            const int other = adj.neighbour[t][i];
            if (other >= 0 && static_cast<unsigned>(other) < t)
                continue;  // counted from the other triangle
            vec3 a = mesh.positions[mesh.triangles[t][i]];
            vec3 b = mesh.positions[mesh.triangles[t][(i + 1) % 3]];
            if (other == EdgeAdjacency::kNonManifold) {
                a += vec3(0.0f);  // -0 and +0 are the same point
                b += vec3(0.0f);
                if (std::lexicographical_compare(&b[0], &b[0] + 3, &a[0], &a[0] + 3))
                    std::swap(a, b);
                if (!non_manifold.insert({a.x, a.y, a.z, b.x, b.y, b.z}).second)
                    continue;
            }
            const double length = glm::length(to_double(b) - to_double(a));
            if (length > 0.0)
                lengths.push_back(length);
        }
    }
}

CameraReport camera_report(const CameraDesc& c, const SceneRenderDefaults& defaults,
                           bool is_default) {
    CameraReport r;
    r.name = c.name;
    r.is_default = is_default;
    r.orthographic = c.orthographic;
    r.yfov_rad = c.yfov;
    r.ymag_m = c.ymag;
    r.origin = to_double(vec3(c.to_world[3]));
    // The resolution render() picks without --resolution (src/render/renderer.cpp).
    r.width = defaults.width.value_or(640);
    r.height = defaults.width ? defaults.height.value_or(0) : 0;
    if (defaults.width && r.height > 0) {
        r.resolution_source = "the scene's resolution";
    } else {
        r.resolution_source = defaults.width ? "the scene's width at the camera's aspect"
                                             : "640 wide at the camera's aspect";
        const double h = std::round(r.width / static_cast<double>(c.natural_aspect()));
        r.height = h >= 1.0 && h <= kMaxResolution ? static_cast<int>(h) : 0;
    }
    if (r.height > 0)
        r.pixel = r.orthographic ? 2.0 * r.ymag_m / r.height : r.yfov_rad / r.height;
    return r;
}

double plane_cell_m(const IrradiancePlaneDesc& p) {
    return std::min(p.size[0] / p.cells[0], p.size[1] / p.cells[1]);
}

LobeEstimate estimate_lobe(std::vector<double> lengths, const DiffractionConfig& config) {
    LobeEstimate e;
    e.candidate_edges = lengths.size();
    e.max_effective_m = 2.0 * config.footprint_radius();
    if (lengths.empty())
        return e;
    std::sort(lengths.begin(), lengths.end());
    e.e_min = lengths.front();
    e.e_max = lengths.back();
    e.e_median = median_of_sorted(lengths);
    // One lobe sees no more of an edge than the beam's footprint holds.
    const auto width = [&](double edge) {
        return kLobeWidthFactor * config.wavelength_m / std::min(edge, e.max_effective_m);
    };
    e.width_median = width(e.e_median);
    e.width_shortest = width(e.e_min);
    e.width_longest = width(e.e_max);
    return e;
}

std::vector<SensorCheck> sensor_checks(const Report& r) {
    std::vector<SensorCheck> checks;
    const glm::dvec3 center = r.diffraction.center;
    const auto linear = [&](SensorCheck& s, double element_m, const glm::dvec3& from,
                            const char* what) {
        s.element_m = element_m;
        s.distance_m = glm::length(center - from);
        if (s.distance_m > 0.0 && std::isfinite(element_m))
            s.resolution_rad = element_m / s.distance_m;
        else
            s.unknown_reason = std::string(what) + " is at the centre of the diffracting geometry";
    };
    for (const CameraReport& c : r.cameras) {
        SensorCheck s;
        s.kind = "camera";
        s.name = c.name;
        s.unit = "pixel";
        if (c.height == 0)
            s.unknown_reason = "its aspect ratio gives no valid image height";
        else if (c.orthographic)
            linear(s, c.pixel, c.origin, "the camera");
        else
            s.resolution_rad = c.pixel;
        checks.push_back(s);
    }
    for (const IrradiancePlaneDesc& p : r.planes) {
        SensorCheck s;
        s.kind = "irradiance plane";
        s.name = p.name;
        s.unit = "cell";
        linear(s, plane_cell_m(p), {p.center[0], p.center[1], p.center[2]}, "the plane's centre");
        checks.push_back(s);
    }
    return checks;
}

Report build_report(const Scene& scene, const std::string& path) {
    const detail::SceneData& data = scene.data();
    Report r;
    r.scene = path;
    r.summary = scene.summary();
    r.warnings = r.summary.warnings;
    r.materials = data.materials.size();
    for (const CameraDesc& c : data.cameras)
        r.cameras.push_back(camera_report(c, data.defaults, false));
    if (data.cameras.empty())
        r.cameras.push_back(camera_report(detail::default_camera(data), data.defaults, true));
    r.planes = data.irradiance_planes;

    // Checked even when nothing diffracts, as render() does.
    DiffractionReport& d = r.diffraction;
    d.config = resolve_diffraction(data.defaults.diffraction);
    d.wavelength_from_scene = data.defaults.diffraction.wavelength_m.has_value();
    d.enabled = data.footprint != nullptr;

    std::vector<double> lengths;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (unsigned m = 0; m < data.meshes.size(); ++m) {
        const Mesh& mesh = data.meshes[m];
        if (!d.enabled || !data.materials.at(static_cast<std::size_t>(mesh.material)).diffraction) {
            r.edges.add(build_edge_adjacency(mesh));
            continue;
        }
        // The footprint query holds the adjacency of the diffracting meshes.
        MeshReport mr;
        mr.name = mesh.name;
        mr.triangles = mesh.triangles.size();
        mr.edges.add(data.footprint->adjacency(m));
        r.edges.add(data.footprint->adjacency(m));
        d.meshes.push_back(mr);
        candidate_edge_lengths(*data.footprint, mesh, m, lengths);
        for (const vec3& p : mesh.positions) {
            lo = glm::min(lo, to_double(p));
            hi = glm::max(hi, to_double(p));
        }
    }
    if (!d.enabled) {
        const std::size_t unused = r.summary.diffracting_materials;
        d.reason = unused == 0 ? "no material has extras.fsdiff.diffraction"
                               : count_of(unused, "material") +
                                     " with extras.fsdiff.diffraction, but no mesh uses them";
        return r;
    }
    d.reason = count_of(r.summary.diffracting_materials, "material") + ", " +
               count_of(r.summary.diffracting_meshes, "mesh") + ", " +
               count_of(r.summary.diffracting_triangles, "triangle");
    for (const auto& mat : data.materials)
        if (mat.diffraction)
            d.materials.push_back(mat.name);
    if (!d.wavelength_from_scene)
        r.warnings.push_back(
            "the scene sets neither extras.fsdiff.wavelength nor frequency: diffraction uses the "
            "550 nm default (render --wavelength or --frequency overrides it)");

    d.center = lo.x <= hi.x ? 0.5 * (lo + hi) : glm::dvec3(0.0);
    d.lobe = estimate_lobe(std::move(lengths), d.config);
    d.sensors = sensor_checks(r);
    return r;
}

// ---------------------------------------------------------------- text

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

std::string sensor_line(const SensorCheck& s, const LobeEstimate& lobe) {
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
    return line + verdict(lobe.width_median, s.resolution_rad, s.unit) + " (" +
           num(lobe.width_shortest / s.resolution_rad, 3) + " " + s.unit +
           "s at the shortest candidate edge, " + num(lobe.width_longest / s.resolution_rad, 3) +
           " at the longest)";
}

std::string report_text(const Report& r) {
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
    const DiffractionConfig& c = d.config;
    line("wavelength",
         num(c.wavelength_m, 6) + " m (" +
             num(frequency_of_wavelength(c.wavelength_m), 6) + " Hz, " +
             (d.wavelength_from_scene ? "from the scene)"
                                      : "the 550 nm default: the scene sets no wavelength)"));
    line("beam sigma", num(c.sigma_m) + " m (" + num(c.sigma_m / c.wavelength_m) + " wavelengths)");
    line("footprint radius R_f",
         num(c.footprint_radius()) + " m (" + num(c.aperture.footprint_sigmas) + " sigma)");
    line("far-field distance",
         num(c.far_field_m) + " m (" + num(c.far_field_m / c.wavelength_m) + " wavelengths)");
    line("max diffractions per path", std::to_string(c.max_diffractions));
    list_capped(out, d.meshes, "diffracting meshes", [](const MeshReport& m) {
        return "diffracting mesh '" + m.name + "': " + std::to_string(m.triangles) +
               " triangles, " + edge_summary(m.edges);
    });
    const LobeEstimate& e = d.lobe;
    line("silhouette-candidate edges", std::to_string(e.candidate_edges));
    if (e.candidate_edges > 0) {
        line("candidate edge length", "shortest " + num(e.e_min) + " m, median " + num(e.e_median) +
                                          " m, longest " + num(e.e_max) + " m");
        line("lobe width 0.65 lambda / min(e, 2 R_f = " + num(e.max_effective_m) + " m)",
             "median edge " + num(e.width_median) + " rad, shortest edge " + num(e.width_shortest) +
                 " rad, longest edge " + num(e.width_longest) + " rad");
    }
    list_capped(out, d.sensors, "sensors",
                [&](const SensorCheck& sc) { return sensor_line(sc, e); });
    return out;
}

// ---------------------------------------------------------------- JSON

Json report_json(const Report& r) {
    const SceneSummary& s = r.summary;
    Json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = r.scene;
    j["meshes"] = s.meshes;
    j["triangles"] = s.triangles;
    j["degenerate_triangles_skipped"] = s.degenerate_skipped;
    r.edges.to_json(j);
    j["materials"] = r.materials;
    j["lights"] = {{"point", s.point_lights},
                   {"spot", s.spot_lights},
                   {"directional", s.directional_lights},
                   {"emissive_triangles", s.emissive_triangles}};
    j["cameras"] = Json::array();
    for (const CameraReport& c : r.cameras) {
        Json cj;
        cj["name"] = c.name;
        cj["default"] = c.is_default;
        cj["projection"] = c.orthographic ? "orthographic" : "perspective";
        if (c.orthographic)
            cj["ymag_m"] = c.ymag_m;
        else
            cj["yfov_rad"] = c.yfov_rad;
        cj["width"] = c.width;
        cj["height"] = c.height > 0 ? Json(c.height) : Json(nullptr);
        cj["resolution_source"] = c.resolution_source;
        cj[c.orthographic ? "pixel_m" : "pixel_rad"] = number_or_null(c.pixel);
        j["cameras"].push_back(cj);
    }
    j["irradiance_planes"] = Json::array();
    for (const IrradiancePlaneDesc& p : r.planes)
        j["irradiance_planes"].push_back(
            {{"name", p.name},
             {"center_m", p.center},
             {"size_m", p.size},
             {"cells", p.cells},
             {"cell_m", {p.size[0] / p.cells[0], p.size[1] / p.cells[1]}},
             {"mode", p.hemisphere ? "planar_hemisphere" : "scalar_sphere"}});

    const DiffractionReport& d = r.diffraction;
    Json dj;
    dj["enabled"] = d.enabled;
    dj["reason"] = d.reason;
    if (d.enabled) {
        const DiffractionConfig& c = d.config;
        dj["materials"] = d.materials;
        dj["meshes"] = s.diffracting_meshes;
        dj["triangles"] = s.diffracting_triangles;
        dj["wavelength_m"] = c.wavelength_m;
        dj["frequency_hz"] = frequency_of_wavelength(c.wavelength_m);
        dj["wavelength_source"] = d.wavelength_from_scene ? "scene" : "default";
        dj["sigma_m"] = c.sigma_m;
        dj["sigma_wavelengths"] = c.sigma_m / c.wavelength_m;
        dj["footprint_radius_m"] = c.footprint_radius();
        dj["far_field_m"] = c.far_field_m;
        dj["max_diffractions"] = c.max_diffractions;
        dj["diffracting_meshes"] = Json::array();
        for (const MeshReport& m : d.meshes) {
            Json mj;
            mj["name"] = m.name;
            mj["triangles"] = m.triangles;
            m.edges.to_json(mj);
            dj["diffracting_meshes"].push_back(mj);
        }
        const LobeEstimate& e = d.lobe;
        dj["candidate_edges"] = e.candidate_edges;
        dj["candidate_edge_length_m"] = {{"min", number_or_null(e.e_min)},
                                         {"median", number_or_null(e.e_median)},
                                         {"max", number_or_null(e.e_max)}};
        dj["max_effective_edge_m"] = e.max_effective_m;
        dj["lobe_width_rad"] = {{"median_edge", number_or_null(e.width_median)},
                                {"shortest_edge", number_or_null(e.width_shortest)},
                                {"longest_edge", number_or_null(e.width_longest)}};
        dj["geometry_center_m"] = {d.center.x, d.center.y, d.center.z};
        dj["sensors"] = Json::array();
        for (const SensorCheck& sc : d.sensors) {
            Json sj;
            sj["kind"] = sc.kind == "camera" ? "camera" : "irradiance_plane";
            sj["name"] = sc.name;
            sj["unit"] = sc.unit;
            sj["resolution_rad"] = number_or_null(sc.resolution_rad);
            if (std::isfinite(sc.element_m)) {
                sj["element_m"] = sc.element_m;
                sj["distance_m"] = sc.distance_m;
            }
            const bool known = std::isfinite(sc.resolution_rad) && e.candidate_edges > 0;
            sj["lobe_width_in_units"] =
                known ? Json{{"median_edge", e.width_median / sc.resolution_rad},
                             {"shortest_edge", e.width_shortest / sc.resolution_rad},
                             {"longest_edge", e.width_longest / sc.resolution_rad}}
                      : Json(nullptr);
            sj["visible"] = known ? Json(e.width_median >= sc.resolution_rad) : Json(nullptr);
            if (!sc.unknown_reason.empty())
                sj["unknown_reason"] = sc.unknown_reason;
            dj["sensors"].push_back(sj);
        }
    }
    j["diffraction"] = dj;
    j["warnings"] = r.warnings;
    return j;
}

}  // namespace

CLI::App* add_inspect_command(CLI::App& app, InspectOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "inspect",
        "Print what a scene holds (meshes, triangles, welded vertices, feature, boundary and "
        "non-manifold edges, materials, lights, sensors, wavelength) and which effects a render "
        "will simulate, and why");
    cmd->add_option("scene", o.scene, "Scene file (.gltf or .glb)")->required()->type_name("FILE");
    cmd->add_option("--json", o.json, "Also write the same facts as JSON")->type_name("FILE.json");
    cmd->footer(
        "Diffraction visibility: the lobe's angular width is about 0.65 lambda / e_eff (S2.28), "
        "e_eff = min(e, 2 R_f) (one lobe sees no more of an edge than the beam's footprint), e "
        "the median length of the silhouette-candidate (boundary, non-manifold or feature) edges "
        "of the diffracting meshes; also given for the shortest and longest edge. It is compared "
        "with each sensor's angular resolution: a perspective camera's pixel subtends yfov / "
        "height (at the resolution render would use), an orthographic pixel (2 ymag / height) "
        "and an irradiance-plane cell (its smaller side) subtend their size over their distance "
        "to the centre of the diffracting meshes' bounding box. Diffraction is visible where the "
        "lobe is at least one pixel or cell wide. This is the width of the lobe's main peak: its "
        "tails, which carry power into geometric shadows, are not part of it.");
    return cmd;
}

int run_inspect(const InspectOptions& o) {
    if (!o.json.empty()) {
        require_extension("--json", o.json, ".json");
        check_output_path(o.json);
    }
    const std::shared_ptr<Scene> scene = load_scene(o.scene);
    if (!o.json.empty())
        check_outputs_distinct({o.json}, scene->input_files());
    const Report report = build_report(*scene, o.scene);
    for (const auto& w : report.warnings)
        std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!o.json.empty()) {
        const std::string text = report_json(report).dump(2) + "\n";
        write_atomically(o.json, [&](const std::string& tmp) {
            std::ofstream f(tmp);
            f << text;
            if (!f.flush())
                throw Error(Error::Kind::Runtime, o.json + ": cannot write");
        });
    }
    const std::string text = report_text(report);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return 0;
}

}  // namespace fsdiff::cli
