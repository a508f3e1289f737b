// scene_report_json: the report of fsdiff/inspect.h as `fsdiff inspect
// --json` writes it.
#include <cmath>
#include <nlohmann/json.hpp>

#include "fsdiff/inspect.h"
#include "fsdiff/units.h"
#include "fsdiff/version.h"

namespace fsdiff {

namespace {

using Json = nlohmann::ordered_json;

Json number_or_null(double v) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}

void edges_json(const EdgeCounts& e, Json& j) {
    j["welded_vertices"] = e.welded_vertices;
    j["edges"] = e.edges;
    j["boundary_edges"] = e.boundary;
    j["non_manifold_edges"] = e.non_manifold;
    j["feature_edges"] = e.feature;
    j["inconsistent_winding_edges"] = e.inconsistent;
}

Json camera_json(const CameraReport& c) {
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
    return cj;
}

Json sensor_json(const SensorCheck& sc, const LobeWidthEstimate& e) {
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
        known ? Json{{"median_edge", e.width_median_rad / sc.resolution_rad},
                     {"shortest_edge", e.width_shortest_rad / sc.resolution_rad},
                     {"longest_edge", e.width_longest_rad / sc.resolution_rad}}
              : Json(nullptr);
    sj["visible"] = known ? Json(e.width_median_rad >= sc.resolution_rad) : Json(nullptr);
    if (!sc.unknown_reason.empty())
        sj["unknown_reason"] = sc.unknown_reason;
    return sj;
}

Json diffraction_json(const DiffractionReport& d, const SceneSummary& s) {
    Json dj;
    dj["enabled"] = d.enabled;
    dj["reason"] = d.reason;
    if (d.enabled) {
        dj["materials"] = d.materials;
        dj["meshes"] = s.diffracting_meshes;
        dj["triangles"] = s.diffracting_triangles;
        dj["wavelength_m"] = d.wavelength_m;
        dj["frequency_hz"] = frequency_of_wavelength(d.wavelength_m);
        dj["wavelength_source"] = d.wavelength_from_scene ? "scene" : "default";
        dj["sigma_m"] = d.sigma_m;
        dj["sigma_wavelengths"] = d.sigma_m / d.wavelength_m;
        dj["footprint_radius_m"] = d.footprint_radius_m;
        dj["far_field_m"] = d.far_field_m;
        dj["max_diffractions"] = d.max_diffractions;
        dj["diffracting_meshes"] = Json::array();
        for (const MeshReport& m : d.meshes) {
            Json mj;
            mj["name"] = m.name;
            mj["triangles"] = m.triangles;
            edges_json(m.edges, mj);
            dj["diffracting_meshes"].push_back(mj);
        }
        const LobeWidthEstimate& e = d.lobe;
        dj["candidate_edges"] = e.candidate_edges;
        dj["candidate_edge_length_m"] = {{"min", number_or_null(e.e_min_m)},
                                         {"median", number_or_null(e.e_median_m)},
                                         {"max", number_or_null(e.e_max_m)}};
        dj["max_effective_edge_m"] = e.max_effective_m;
        dj["lobe_width_rad"] = {{"median_edge", number_or_null(e.width_median_rad)},
                                {"shortest_edge", number_or_null(e.width_shortest_rad)},
                                {"longest_edge", number_or_null(e.width_longest_rad)}};
        dj["geometry_center_m"] = d.center_m;
        dj["sensors"] = Json::array();
        for (const SensorCheck& sc : d.sensors)
            dj["sensors"].push_back(sensor_json(sc, e));
    }
    return dj;
}

}  // namespace

std::string scene_report_json(const SceneReport& r) {
    const SceneSummary& s = r.summary;
    Json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = r.scene;
    j["meshes"] = s.meshes;
    j["triangles"] = s.triangles;
    j["degenerate_triangles_skipped"] = s.degenerate_skipped;
    edges_json(r.edges, j);
    j["materials"] = r.materials;
    j["lights"] = {{"point", s.point_lights},
                   {"spot", s.spot_lights},
                   {"directional", s.directional_lights},
                   {"emissive_triangles", s.emissive_triangles}};
    j["cameras"] = Json::array();
    for (const CameraReport& c : r.cameras)
        j["cameras"].push_back(camera_json(c));
    j["irradiance_planes"] = Json::array();
    for (const IrradiancePlaneDesc& p : r.planes)
        j["irradiance_planes"].push_back(
            {{"name", p.name},
             {"center_m", p.center},
             {"size_m", p.size},
             {"cells", p.cells},
             {"cell_m", {p.size[0] / p.cells[0], p.size[1] / p.cells[1]}},
             {"mode", p.hemisphere ? "planar_hemisphere" : "scalar_sphere"}});

    j["diffraction"] = diffraction_json(r.diffraction, s);
    j["warnings"] = r.warnings;
    return j.dump(2) + "\n";
}

}  // namespace fsdiff
