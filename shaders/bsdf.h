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
//  - Weights are for radiance transport: a refraction includes the change
//    of radiance across the interface, 1 / eta^2, and reports eta (the
//    ratio n_t / n_i of the medium entered to the one left) so that
//    importance transport (light tracing) can undo it (render/scatter.h).
//  - flags() says which kinds of lobe the shader has (BsdfFlags); a shader
//    whose every lobe is a delta has is_delta().
//  - reflectance_hint() is the shader's largest albedo (directional-
//    hemispherical reflectance) away from grazing incidence, in [0, 1]: the
//    largest component of its colour, 1 for glass. It weighs the choice
//    between a diffraction lobe and the shader (render/diffraction_vertex.h).
//
// A new shader: one file in shaders/ with its class and its make_* function,
// and one line in the table of shaders/registry.cpp (plus its file in the
// shaders' source list of CMakeLists.txt).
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
    float eta = 1.0f;  ///< n_t / n_i for a refraction, else 1
};

/// Kinds of lobe, as bits of Bsdf::flags().
enum BsdfFlags : unsigned {
    kBsdfReflection = 1u << 0,    ///< scatters into the hemisphere of wo
    kBsdfTransmission = 1u << 1,  ///< scatters into the other hemisphere
    kBsdfDiffuse = 1u << 2,       ///< a lobe spread over the hemisphere
    kBsdfGlossy = 1u << 3,        ///< a lobe of finite width around a direction
    kBsdfSpecular = 1u << 4,      ///< a delta lobe (only sample() reaches it)
};

class Bsdf {
  public:
    virtual ~Bsdf() = default;
    virtual Spectrum eval(const vec3& wo, const vec3& wi) const = 0;
    virtual float pdf(const vec3& wo, const vec3& wi) const = 0;
    /// u: two uniform numbers for the direction; uc: one for a discrete choice.
    virtual std::optional<BsdfSample> sample(const vec3& wo, vec2 u, float uc) const = 0;
    /// BsdfFlags of the shader's lobes.
    virtual unsigned flags() const = 0;
    /// The largest albedo away from grazing incidence, in [0, 1] (see above).
    virtual float reflectance_hint() const = 0;
    /// True when every lobe is a delta (NEE is pointless then).
    bool is_delta() const { return (flags() & (kBsdfDiffuse | kBsdfGlossy)) == 0; }
    /// Short name of the model ("lambert", ...), for reports.
    virtual std::string name() const = 0;
};

}  // namespace fsdiff
