// What a loaded scene holds (geometry, edges, materials, lights, sensors)
// and which effects a render of it will simulate, and why: the report of
// `fsdiff inspect` (README.md), with its text and JSON renderings.
//
// For diffraction it compares the lobe's angular width, about
// kLobeWidthFactor (0.65) lambda / e_eff (S2.28) with e_eff = min(e, 2 R_f) for the scene's
// silhouette-candidate edge lengths e, with the angular resolution of each
// sensor. Lengths in metres, angles in radians; a value that cannot be
// known is kUnknownValue, a NaN (null in the JSON).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "fsdiff/scene.h"

namespace fsdiff {

/// The lobe's angular width is about kLobeWidthFactor * lambda / e (S2.28),
/// for an edge of effective length e: what inspect compares with a
/// sensor's resolution.
constexpr double kLobeWidthFactor = 0.65;

/// What a report holds where a value cannot be known.
constexpr double kUnknownValue = std::numeric_limits<double>::quiet_NaN();

/// Edges after welding vertices by exact position (a mesh, or a sum over meshes).
struct EdgeCounts {
    std::size_t welded_vertices = 0, edges = 0, boundary = 0, non_manifold = 0;
    std::size_t feature = 0;       ///< between two faces that are not coplanar
    std::size_t inconsistent = 0;  ///< two faces traverse it in the same direction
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
    /// The resolution render() uses without RenderSettings::width/height;
    /// height 0: the camera's aspect gives no valid height.
    int width = 0, height = 0;
    std::string resolution_source;  ///< where width and height come from
    /// rad (perspective: yfov / height) or m (orthographic); unknown if height is 0.
    double pixel = kUnknownValue;
    std::array<double, 3> origin_m{0, 0, 0};  ///< world
};

/// One sensor's angular resolution, against which the lobe's width is judged.
struct SensorCheck {
    std::string kind;  ///< "camera" or "irradiance plane"
    std::string name;
    std::string unit;  ///< "pixel" or "cell"
    /// Linear element size (orthographic pixel, cell); unknown for an angular one.
    double element_m = kUnknownValue;
    double distance_m = kUnknownValue;  ///< from the sensor to the diffracting geometry's centre
    double resolution_rad = kUnknownValue;
    std::string unknown_reason;  ///< why resolution_rad is unknown
};

/// The lobe width kLobeWidthFactor lambda / min(e, 2 R_f) over the candidate edges.
struct LobeWidthEstimate {
    std::size_t candidate_edges = 0;  ///< distinct silhouette-candidate edges
    /// Their lengths; unknown without any.
    double e_min_m = kUnknownValue, e_median_m = kUnknownValue, e_max_m = kUnknownValue;
    double max_effective_m = 0;  ///< 2 R_f
    /// For the median, shortest and longest edge; unknown without any.
    double width_median_rad = kUnknownValue, width_shortest_rad = kUnknownValue,
           width_longest_rad = kUnknownValue;
};

struct DiffractionReport {
    bool enabled = false;
    std::string reason;  ///< why on or off, one phrase
    /// The resolved parameters a render would use (checked even when off).
    double wavelength_m = 0, sigma_m = 0;
    double footprint_sigmas = 0, footprint_radius_m = 0;  ///< R_f / sigma, R_f
    double far_field_m = 0;
    int max_diffractions = 0;
    bool wavelength_from_scene = false;  ///< false: the kDefaultWavelength_m default
    // With diffraction on:
    std::vector<std::string> materials;  ///< names of the diffracting materials
    std::vector<MeshReport> meshes;      ///< the diffracting meshes
    LobeWidthEstimate lobe;
    std::array<double, 3> center_m{0, 0, 0};  ///< of the diffracting meshes' bounding box
    std::vector<SensorCheck> sensors;         ///< cameras first, then irradiance planes
};

struct SceneReport {
    std::string scene;  ///< the scene's name as the caller gave it
    SceneSummary summary;
    std::size_t materials = 0;
    EdgeCounts edges;                   ///< over all meshes
    std::vector<CameraReport> cameras;  ///< in file order; the default one if none
    std::vector<IrradiancePlaneDesc> planes;
    DiffractionReport diffraction;
    std::vector<std::string> warnings;  ///< the loader's, then the report's own
};

/// The report of `scene`. Throws fsdiff::Error (Usage) when the scene's
/// diffraction parameters are impossible, as render() does.
SceneReport inspect_scene(const Scene& scene, const std::string& scene_name);

/// One fact per line, "key: value" (stable for grep); lists stop after 20
/// entries with "... and N more".
std::string scene_report_text(const SceneReport& report);

/// The same facts as a JSON object (keys in README.md), indented by 2,
/// with a final newline.
std::string scene_report_json(const SceneReport& report);

}  // namespace fsdiff
