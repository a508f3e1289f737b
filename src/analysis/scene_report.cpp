// inspect_scene: the facts of fsdiff/inspect.h, from the scene as the
// renderer holds it (docs/ALGORITHM.md section 7 for the lobe-width estimate).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "fsdiff/inspect.h"
#include "fsdiff/render.h"
#include "geometry/edge_adjacency.h"
#include "render/diffraction_vertex.h"
#include "render/scene_data.h"
#include "render/sensor.h"

namespace fsdiff {

namespace {

glm::dvec3 to_glm(const std::array<double, 3>& v) {
    return {v[0], v[1], v[2]};
}

void add(EdgeCounts& c, const EdgeAdjacency& a) {
    c.welded_vertices += a.welded_vertices;
    c.edges += a.edges;
    c.boundary += a.boundary_edges;
    c.non_manifold += a.non_manifold_edges;
    c.feature += a.feature_edges;
    c.inconsistent += a.inconsistent_edges;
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
            const double length = glm::length(glm::dvec3(b) - glm::dvec3(a));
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
    const glm::dvec3 origin = glm::dvec3(vec3(c.to_world[3]));
    r.origin_m = {origin.x, origin.y, origin.z};
    // The resolution render() picks without --resolution (render/sensor.h).
    r.width = defaults.width.value_or(kDefaultImageWidth);
    r.height = defaults.width ? defaults.height.value_or(0) : 0;
    if (defaults.width && r.height > 0) {
        r.resolution_source = "the scene's resolution";
    } else {
        r.resolution_source =
            defaults.width ? "the scene's width at the camera's aspect"
                           : std::to_string(kDefaultImageWidth) + " wide at the camera's aspect";
        const double h = height_at_camera_aspect(c, r.width);
        r.height = h >= 1.0 && h <= kMaxResolution ? static_cast<int>(h) : 0;
    }
    if (r.height > 0)
        r.pixel = r.orthographic ? 2.0 * r.ymag_m / r.height : r.yfov_rad / r.height;
    return r;
}

double plane_cell_m(const IrradiancePlaneDesc& p) {
    return std::min(p.size[0] / p.cells[0], p.size[1] / p.cells[1]);
}

LobeWidthEstimate estimate_lobe(std::vector<double> lengths, const DiffractionConfig& config) {
    LobeWidthEstimate e;
    e.candidate_edges = lengths.size();
    e.max_effective_m = 2.0 * config.footprint_radius();
    if (lengths.empty())
        return e;
    std::sort(lengths.begin(), lengths.end());
    e.e_min_m = lengths.front();
    e.e_max_m = lengths.back();
    e.e_median_m = median_of_sorted(lengths);
    // One lobe sees no more of an edge than the beam's footprint holds.
    const auto width = [&](double edge) {
        return kLobeWidthFactor * config.wavelength_m / std::min(edge, e.max_effective_m);
    };
    e.width_median_rad = width(e.e_median_m);
    e.width_shortest_rad = width(e.e_min_m);
    e.width_longest_rad = width(e.e_max_m);
    return e;
}

std::vector<SensorCheck> sensor_checks(const SceneReport& r) {
    std::vector<SensorCheck> checks;
    const glm::dvec3 center = to_glm(r.diffraction.center_m);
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
            linear(s, c.pixel, to_glm(c.origin_m), "the camera");
        else
            s.resolution_rad = c.pixel;
        checks.push_back(s);
    }
    for (const IrradiancePlaneDesc& p : r.planes) {
        SensorCheck s;
        s.kind = "irradiance plane";
        s.name = p.name;
        s.unit = "cell";
        linear(s, plane_cell_m(p), to_glm(p.center), "the plane's centre");
        checks.push_back(s);
    }
    return checks;
}

std::string count_of(std::size_t n, const std::string& singular) {
    return std::to_string(n) + " " + singular + (n == 1 ? "" : "s");
}

void set_parameters(DiffractionReport& d, const DiffractionConfig& c) {
    d.wavelength_m = c.wavelength_m;
    d.sigma_m = c.sigma_m;
    d.footprint_sigmas = c.aperture.footprint_sigmas;
    d.footprint_radius_m = c.footprint_radius();
    d.far_field_m = c.far_field_m;
    d.max_diffractions = c.max_diffractions;
}

}  // namespace

SceneReport inspect_scene(const Scene& scene, const std::string& scene_name) {
    const detail::SceneData& data = scene.data();
    SceneReport r;
    r.scene = scene_name;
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
    const DiffractionConfig config = resolve_diffraction(data.defaults.diffraction);
    set_parameters(d, config);
    d.wavelength_from_scene = data.defaults.diffraction.wavelength_m.has_value();
    d.enabled = data.footprint != nullptr;

    std::vector<double> lengths;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (unsigned m = 0; m < data.meshes.size(); ++m) {
        const Mesh& mesh = data.meshes[m];
        if (!d.enabled || !data.materials.at(static_cast<std::size_t>(mesh.material)).diffraction) {
            add(r.edges, build_edge_adjacency(mesh));
            continue;
        }
        // The footprint query holds the adjacency of the diffracting meshes.
        MeshReport mr;
        mr.name = mesh.name;
        mr.triangles = mesh.triangles.size();
        add(mr.edges, data.footprint->adjacency(m));
        add(r.edges, data.footprint->adjacency(m));
        d.meshes.push_back(mr);
        candidate_edge_lengths(*data.footprint, mesh, m, lengths);
        for (const vec3& p : mesh.positions) {
            lo = glm::min(lo, glm::dvec3(p));
            hi = glm::max(hi, glm::dvec3(p));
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
            "the scene sets neither extras.fsdiff.wavelength nor frequency: diffraction uses the " +
            std::to_string(static_cast<int>(kDefaultWavelength_m * 1e9 + 0.5)) +
            " nm default (render --wavelength or --frequency overrides it)");

    const glm::dvec3 center = lo.x <= hi.x ? 0.5 * (lo + hi) : glm::dvec3(0.0);
    d.center_m = {center.x, center.y, center.z};
    d.lobe = estimate_lobe(std::move(lengths), config);
    d.sensors = sensor_checks(r);
    return r;
}

}  // namespace fsdiff
