// The scattering-model interface every shader implements.
//
// Contract (all directions unit vectors in the local shading frame, whose +z
// is the surface normal; both point away from the surface):
//  - wo is the direction towards the previous path vertex (the viewer), wi
//    the direction towards the next one (the light).
//  - eval(wo, wi) returns f(wo, wi) * |cos theta_i|: the BSDF times the
//    foreshortening of wi, per steradian (unit sr^-1). Zero for a delta
//    component (those are only reachable by sample()).
//  - pdf(wo, wi) is the solid-angle density (sr^-1) with which sample()
//    produces wi from wo, for the non-delta components only.
//  - sample(wo, u, uc) draws wi and returns weight = eval / pdf (for delta
//    components: the discrete reflectance or transmittance divided by the
//    discrete probability), so the estimator is weight * L(wi).
//  - Shaders are two-sided unless stated: wo.z < 0 means the ray arrived
//    from the back side; opaque shaders then mirror the frame (flip z).
//    wo.z == 0 exactly (grazing in the tangent plane): opaque shaders
//    scatter nothing; the dielectric treats it as arriving from outside.
// Radiance transport only (camera paths); a dielectric includes the 1/eta^2
// radiance scaling on refraction.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/math.h"

namespace fsdiff {

struct BsdfSample {
    vec3 wi;          ///< sampled direction, local frame
    Spectrum weight;  ///< eval(wo, wi) / pdf, or the delta equivalent
    float pdf = 0;    ///< solid-angle density; for delta lobes the discrete probability
    bool delta = false;
};

class Bsdf {
  public:
    virtual ~Bsdf() = default;
    virtual Spectrum eval(const vec3& wo, const vec3& wi) const = 0;
    virtual float pdf(const vec3& wo, const vec3& wi) const = 0;
    /// u: two uniform numbers for the direction; uc: one for a discrete choice.
    virtual std::optional<BsdfSample> sample(const vec3& wo, vec2 u, float uc) const = 0;
    /// True when every component is a delta lobe (NEE is pointless then).
    virtual bool is_delta() const = 0;
    /// Short name of the model ("lambert", ...), for reports.
    virtual std::string name() const = 0;
};

}  // namespace fsdiff
