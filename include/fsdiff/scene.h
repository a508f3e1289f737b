// Loading a scene. A Scene is immutable once loaded and may be rendered
// many times, from several threads.
//
// Units: lengths in metres (glTF). Light units are documented in
// docs/SCENE_FORMAT.md (radiometric: W, W/sr, W m^-2, W m^-2 sr^-1).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fsdiff/units.h"

namespace fsdiff {

namespace detail {
struct SceneData;
}

/// Free-space diffraction parameters (docs/ALGORITHM.md section 8). Every field
/// is optional: a scene file sets some, RenderSettings may override them,
/// and what is left unset takes the default below.
struct DiffractionParameters {
    /// Wavelength, m. The scene gives `wavelength` (m) or `frequency` (Hz;
    /// the rule and its bounds: fsdiff/units.h). Default kDefaultWavelength_m.
    std::optional<double> wavelength_m;
    std::optional<double> sigma_wavelengths;      ///< beam sigma / lambda
    std::optional<double> footprint_sigmas;       ///< R_f / sigma
    std::optional<double> max_edge_over_sigma;    ///< longest edge piece, in sigma
    std::optional<int> max_subdivision_depth;     ///< at most 2^depth pieces per edge
    std::optional<double> far_field_wavelengths;  ///< minimum arriving segment, in lambda
    std::optional<int> max_diffractions;          ///< per path

    static constexpr double kDefaultSigmaWavelengths = 25;
    static constexpr double kMaxSigmaWavelengths = 1e6;
    static constexpr double kDefaultFootprintSigmas = 3;
    static constexpr double kDefaultMaxEdgeOverSigma = 1;
    static constexpr int kDefaultMaxSubdivisionDepth = 5;
    static constexpr double kDefaultFarFieldWavelengths = 20;
    static constexpr int kDefaultMaxDiffractions = 4;

    /// Fields set in `over` replace those of this object.
    DiffractionParameters overridden_by(const DiffractionParameters& over) const;
};

/// An irradiance plane ("radio map"): a rectangle of cells, each recording
/// the power arriving at it (docs/SCENE_FORMAT.md, "Irradiance planes").
/// Frame: the image's x axis is right = normalize(up x normal), its y axis
/// points down (-up, row 0 on the +up edge); the front side is +normal.
struct IrradiancePlaneDesc {
    std::string name;
    std::array<double, 3> center{0, 0, 0};  ///< world, m
    std::array<double, 3> normal{0, 0, 1};  ///< unit, world
    std::array<double, 3> up{0, 1, 0};      ///< unit, world, not parallel to normal
    std::array<double, 2> size{1, 1};       ///< extent along right and up, m
    std::array<int, 2> cells{64, 64};       ///< columns, rows
    /// false: scalar irradiance, int over the whole sphere of L dw (what an
    /// isotropic antenna receives); true: planar irradiance, int over the
    /// front hemisphere of L cos(theta) dw. Both W m^-2.
    bool hemisphere = false;
    /// Estimate by tracing rays from the lights onto the plane (light
    /// tracing, render/light_tracer.h) instead of paths from the cells:
    /// the way to see diffraction of point, spot and directional lights
    /// through narrow apertures and into deep shadow.
    bool light_tracing = false;
};

/// Render settings that a scene file may carry (scene extras.fsdiff);
/// command-line flags override them.
struct SceneRenderDefaults {
    std::optional<int> spp;
    std::optional<int> max_depth;
    std::optional<int> width, height;
    DiffractionParameters diffraction;
};

/// What a loaded scene holds, for reports and `fsdiff inspect`.
struct SceneSummary {
    std::size_t meshes = 0;
    std::size_t triangles = 0;           ///< triangles kept for rendering
    std::size_t degenerate_skipped = 0;  ///< zero-area triangles dropped at load
    std::size_t point_lights = 0, spot_lights = 0, directional_lights = 0;
    std::size_t emissive_triangles = 0;
    std::vector<std::string> cameras;            ///< camera names in file order
    std::vector<std::string> irradiance_planes;  ///< sensor names in file order
    std::size_t diffracting_materials = 0;       ///< materials with extras.fsdiff.diffraction
    std::size_t diffracting_meshes = 0;
    std::size_t diffracting_triangles = 0;
    double build_seconds = 0;           ///< time to build the BVH and the light set
    std::vector<std::string> warnings;  ///< one line each, already printed by nobody
};

class Scene {
  public:
    explicit Scene(std::unique_ptr<detail::SceneData> data);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    const SceneSummary& summary() const;
    const SceneRenderDefaults& render_defaults() const;
    /// Absolute paths of every file the scene was read from (the glTF and
    /// its external buffers), so that no output overwrites an input.
    const std::vector<std::string>& input_files() const;

    const detail::SceneData& data() const { return *data_; }

  private:
    std::unique_ptr<detail::SceneData> data_;
};

/// Loads a glTF 2.0 scene (.gltf or .glb). Throws fsdiff::Error (Input)
/// with a one-line message naming the file and the problem.
std::shared_ptr<Scene> load_scene(const std::string& path);

}  // namespace fsdiff
