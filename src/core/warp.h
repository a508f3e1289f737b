// Warps from the unit square to common domains, with their densities.
// Densities are per unit area of the target domain (solid angle for
// directions).
#pragma once

#include "core/math.h"

namespace fsdiff {

/// Concentric map of [0,1)^2 onto the unit disk (Shirley-Chiu); density 1/pi.
vec2 square_to_disk(vec2 u);
/// Cosine-weighted direction on the +z hemisphere; density cos(theta)/pi.
vec3 square_to_cosine_hemisphere(vec2 u);
/// Uniform direction on the unit sphere; density 1/(4 pi).
vec3 square_to_uniform_sphere(vec2 u);
/// Uniform barycentrics (b1, b2) on a triangle (b0 = 1 - b1 - b2); density 1/area.
vec2 square_to_triangle(vec2 u);

}  // namespace fsdiff
