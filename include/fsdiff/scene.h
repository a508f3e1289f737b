// Loading a scene. A Scene is immutable once loaded and may be rendered
// many times, from several threads.
//
// Units: lengths in metres (glTF). Light units are documented in
// docs/SCENE_FORMAT.md (radiometric: W, W/sr, W m^-2, W m^-2 sr^-1).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fsdiff {

namespace detail {
struct SceneData;
}

/// Render settings that a scene file may carry (scene extras.fsdiff);
/// command-line flags override them.
struct SceneRenderDefaults {
    std::optional<int> spp;
    std::optional<int> max_depth;
    std::optional<int> width, height;
};

/// What a loaded scene holds, for reports and `fsdiff inspect`.
struct SceneSummary {
    std::size_t meshes = 0;
    std::size_t triangles = 0;           ///< triangles kept for rendering
    std::size_t degenerate_skipped = 0;  ///< zero-area triangles dropped at load
    std::size_t point_lights = 0, spot_lights = 0, directional_lights = 0;
    std::size_t emissive_triangles = 0;
    std::vector<std::string> cameras;   ///< camera names in file order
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
