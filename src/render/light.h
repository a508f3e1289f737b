// Lights, in radiometric units (docs/SCENE_FORMAT.md, "Lights"):
//  - point:       radiant intensity I (W/sr) times colour, isotropic
//  - spot:        intensity I (W/sr) on the axis, glTF's smooth cone falloff
//                 between inner and outer angle (squared linear ramp in cos)
//  - directional: irradiance E (W/m^2) on a surface facing the light
//  - area:        one emissive triangle of radiance Le (W m^-2 sr^-1), from
//                 its front side (both sides for double-sided materials)
// All directions are world space, unit length.
#pragma once

#include <limits>
#include <memory>

#include "core/math.h"
#include "geometry/ray_offset.h"

namespace fsdiff {

struct LightSample {
    vec3 wi;            ///< from the reference point towards the light
    Spectrum li{0.0f};  ///< incident radiance, or for delta lights I/r^2 or E
    float pdf = 0.0f;   ///< solid-angle density at the reference point; 1 for delta lights
    /// Shadow ray: from the reference point's offset origin to `target`
    /// (already offset off the light's surface), or to infinity.
    vec3 target{0.0f};
    bool at_infinity = false;
    bool delta = false;
};

/// A ray leaving a light, for light tracing: `power` is the ray's share of
/// the emitted power (W) divided by the density it was drawn with, so that
/// the mean over rays of `power` times any quantity carried along them is
/// the power-weighted integral of that quantity.
struct EmissionSample {
    vec3 o{0.0f}, d{0.0f, 0.0f, 1.0f};  ///< origin (world, m), unit direction
    Spectrum power{0.0f};               ///< W per unit (area x solid angle) density
};

/// Where a light is, for proposals that aim at it (render/edge_connection.h):
/// a point light's or spot's position, an area light's centroid, or for a
/// directional light `direction`, the direction its light travels.
struct LightAnchor {
    vec3 position{0.0f};
    vec3 direction{0.0f};
    bool at_infinity = false;
};

class Light {
  public:
    virtual ~Light() = default;
    /// Samples incident light at world point `ref`; pdf 0 means no sample.
    virtual LightSample sample(const vec3& ref, vec2 u) const = 0;
    /// Samples a ray leaving the light (four uniform numbers). Directional
    /// lights shoot from a disc of radius `scene_radius` perpendicular to
    /// their direction, covering the bounding sphere at `scene_center`.
    /// power 0 means no ray.
    virtual EmissionSample sample_emission(vec2 u_position, vec2 u_direction,
                                           const vec3& scene_center, float scene_radius) const = 0;
    /// The density per unit solid angle with which sample_emission draws
    /// the direction d (unit, leaving the light) of a light at a point (a
    /// point light, a spot); 0 for the others, whose rays also draw an
    /// origin.
    virtual float emission_direction_pdf(const vec3& d) const = 0;
    /// Total emitted power estimate (W), used to choose lights.
    virtual float power(float scene_radius) const = 0;
    virtual bool is_delta() const = 0;
    virtual LightAnchor anchor() const = 0;
};

std::unique_ptr<Light> make_point_light(const vec3& position, const Spectrum& intensity);
/// `direction` is the cone axis (unit), angles in radians, 0 <= inner < outer <= pi/2.
std::unique_ptr<Light> make_spot_light(const vec3& position, const vec3& direction,
                                       const Spectrum& intensity, float inner_angle,
                                       float outer_angle);
/// `direction` is the direction the light travels (unit).
std::unique_ptr<Light> make_directional_light(const vec3& direction, const Spectrum& irradiance);

/// One emissive triangle. Its vertices are copied.
class AreaLight final : public Light {
  public:
    AreaLight(const vec3& v0, const vec3& v1, const vec3& v2, const Spectrum& radiance,
              bool double_sided);
    LightSample sample(const vec3& ref, vec2 u) const override;
    EmissionSample sample_emission(vec2 u_position, vec2 u_direction, const vec3& scene_center,
                                   float scene_radius) const override;
    float emission_direction_pdf(const vec3&) const override { return 0.0f; }
    float power(float scene_radius) const override;
    bool is_delta() const override { return false; }
    LightAnchor anchor() const override { return {(v0_ + v1_ + v2_) / 3.0f, vec3(0.0f), false}; }

    /// Radiance leaving the triangle towards direction w (pointing away from it).
    Spectrum emitted(const vec3& w) const;
    /// Solid-angle density with which sample() picks the point `p_light`
    /// (on this triangle) seen from `ref`, along direction wi = unit(p_light - ref).
    float pdf(const vec3& ref, const vec3& p_light, const vec3& wi) const;

  private:
    vec3 v0_, v1_, v2_, n_;  // n_: unit front normal
    float area_;
    Spectrum radiance_;
    bool double_sided_;
};

}  // namespace fsdiff
