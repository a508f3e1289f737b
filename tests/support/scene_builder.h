// Builds scenes in C++ for tests, without going through glTF.
#pragma once

#include <memory>
#include <vector>

#include "fsdiff/scene.h"
#include "render/scene_data.h"
#include "shaders/registry.h"

namespace fsdiff::test {

class SceneBuilder {
  public:
    SceneBuilder();

    /// Returns the material index.
    int material(std::unique_ptr<Bsdf> bsdf, const Spectrum& emission = Spectrum(0.0f),
                 bool double_sided = false);
    /// A parallelogram corner, corner+u, corner+u+v, corner+v; front normal u x v.
    void quad(const vec3& corner, const vec3& u, const vec3& v, int material);
    /// An axis-aligned box whose faces point inwards (an enclosure).
    void box_inward(const vec3& lo, const vec3& hi, int material);
    /// A closed sphere of `rings` latitude bands and 2 `rings` longitude
    /// segments, one welded mesh whose faces point inwards (an enclosure
    /// without corners: neighbouring faces meet at 180 degrees less
    /// pi / rings).
    void sphere_inward(const vec3& center, float radius, int rings, int material);
    /// A closed axis-aligned box, one welded mesh of 12 triangles, faces
    /// pointing outwards (a solid obstacle: a building, a screen).
    void box_solid(const vec3& lo, const vec3& hi, int material);
    /// A closed slab [xs.front, xs.back] x [ys.front, ys.back] x [z0, z1]:
    /// one welded mesh, faces outwards, its two large faces cut into the
    /// grid of the (increasing) coordinates xs and ys and its sides cut to
    /// match (so that the footprint of a lobe holds small triangles).
    void slab_solid(const std::vector<float>& xs, const std::vector<float>& ys, float z0, float z1,
                    int material);
    /// An irradiance plane (fsdiff/scene.h IrradiancePlaneDesc).
    IrradiancePlaneDesc& irradiance_plane(const std::string& name, const glm::dvec3& center,
                                          const glm::dvec3& normal, const glm::dvec3& up,
                                          glm::dvec2 size, glm::ivec2 cells);
    /// The material's diffraction switch (extras.fsdiff.diffraction).
    void set_diffraction(int material, bool on = true);
    void point_light(const vec3& position, const Spectrum& intensity);
    /// Orthographic camera at `eye` looking along `forward` with `up`, half
    /// height `ymag` (half width follows the image aspect).
    void orthographic_camera(const vec3& eye, const vec3& forward, const vec3& up, float ymag);
    void perspective_camera(const vec3& eye, const vec3& forward, const vec3& up, float yfov);

    detail::SceneData& data() { return *data_; }
    /// Finalises (lights, BVH) and hands the scene over; the builder is empty afterwards.
    std::shared_ptr<Scene> build();

  private:
    std::unique_ptr<detail::SceneData> data_;
};

/// Camera-to-world matrix of a camera at `eye` looking along `forward`.
mat4 look_along(const vec3& eye, const vec3& forward, const vec3& up);

}  // namespace fsdiff::test
