// A triangle mesh in world coordinates (metres), after node transforms.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace fsdiff {

struct Mesh {
    std::string name;                   ///< "mesh name/primitive index", for messages
    std::vector<vec3> positions;        ///< world space, m
    std::vector<glm::uvec3> triangles;  ///< indices into positions; CCW = front face
    int material = 0;                   ///< index into SceneData::materials

    /// Unnormalised geometric normal (v1 - v0) x (v2 - v0): its length is
    /// twice the area, its direction the front side (glTF: CCW winding).
    vec3 area_normal(std::size_t tri) const {
        const glm::uvec3 t = triangles[tri];
        return glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
    }
};

}  // namespace fsdiff
