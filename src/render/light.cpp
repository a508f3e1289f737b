#include "render/light.h"

#include "core/warp.h"

namespace fsdiff {

namespace {

// Light from a point at p with intensity I (W/sr) towards ref: E = I / r^2.
LightSample from_point(const vec3& p, const vec3& ref, const Spectrum& intensity) {
    LightSample s;
    const vec3 to = p - ref;
    const float r2 = glm::dot(to, to);
    if (!(r2 > 0.0f))
        return s;
    s.wi = to / std::sqrt(r2);
    s.li = intensity / r2;
    s.pdf = 1.0f;
    s.target = p;
    s.delta = true;
    return s;
}

class PointLight final : public Light {
  public:
    PointLight(const vec3& p, const Spectrum& intensity) : p_(p), intensity_(intensity) {}
    LightSample sample(const vec3& ref, vec2) const override {
        return from_point(p_, ref, intensity_);
    }
    float power(float) const override { return 4.0f * kPi * luminance(intensity_); }
    bool is_delta() const override { return true; }

  private:
    vec3 p_;
    Spectrum intensity_;
};

class SpotLight final : public Light {
  public:
    SpotLight(const vec3& p, const vec3& axis, const Spectrum& intensity, float inner, float outer)
        : p_(p),
          axis_(axis),
          intensity_(intensity),
          cos_inner_(std::cos(inner)),
          cos_outer_(std::cos(outer)) {}
    LightSample sample(const vec3& ref, vec2) const override {
        LightSample s = from_point(p_, ref, intensity_);
        const float f = falloff(glm::dot(-s.wi, axis_));
        if (!(s.pdf > 0.0f && f > 0.0f))
            return LightSample{};
        s.li *= f;
        return s;
    }
    float power(float) const override {
        // Exact: full intensity inside the inner cone, and the squared ramp
        // integrates to a third of the band between the cones.
        return 2.0f * kPi * ((1.0f - cos_inner_) + (cos_inner_ - cos_outer_) / 3.0f) *
               luminance(intensity_);
    }
    bool is_delta() const override { return true; }

  private:
    // glTF KHR_lights_punctual's falloff: a linear ramp in cos(angle) from
    // the outer to the inner cone, squared. (glTF's sample code floors the
    // ramp's width at 1e-3, which dims narrow spots; fsdiff applies the exact
    // ramp, and a hard edge when the two cones coincide in float.)
    float falloff(float cos_angle) const {
        if (cos_angle >= cos_inner_)
            return 1.0f;
        if (!(cos_angle > cos_outer_))
            return 0.0f;
        const float ramp = (cos_angle - cos_outer_) / (cos_inner_ - cos_outer_);
        return ramp * ramp;
    }
    vec3 p_, axis_;
    Spectrum intensity_;
    float cos_inner_, cos_outer_;
};

class DirectionalLight final : public Light {
  public:
    DirectionalLight(const vec3& dir, const Spectrum& irradiance) : dir_(dir), e_(irradiance) {}
    LightSample sample(const vec3&, vec2) const override {
        LightSample s;
        s.wi = -dir_;
        s.li = e_;
        s.pdf = 1.0f;
        s.at_infinity = true;
        s.delta = true;
        return s;
    }
    float power(float scene_radius) const override {
        return kPi * scene_radius * scene_radius * luminance(e_);
    }
    bool is_delta() const override { return true; }

  private:
    vec3 dir_;
    Spectrum e_;
};

}  // namespace

std::unique_ptr<Light> make_point_light(const vec3& position, const Spectrum& intensity) {
    return std::make_unique<PointLight>(position, intensity);
}
std::unique_ptr<Light> make_spot_light(const vec3& position, const vec3& direction,
                                       const Spectrum& intensity, float inner_angle,
                                       float outer_angle) {
    return std::make_unique<SpotLight>(position, direction, intensity, inner_angle, outer_angle);
}
std::unique_ptr<Light> make_directional_light(const vec3& direction, const Spectrum& irradiance) {
    return std::make_unique<DirectionalLight>(direction, irradiance);
}

AreaLight::AreaLight(const vec3& v0, const vec3& v1, const vec3& v2, const Spectrum& radiance,
                     bool double_sided)
    : v0_(v0), v1_(v1), v2_(v2), radiance_(radiance), double_sided_(double_sided) {
    const vec3 c = glm::cross(v1 - v0, v2 - v0);
    area_ = 0.5f * glm::length(c);
    n_ = glm::normalize(c);
}

Spectrum AreaLight::emitted(const vec3& w) const {
    const float c = glm::dot(w, n_);
    if (c > 0.0f || (double_sided_ && c < 0.0f))
        return radiance_;
    return Spectrum(0.0f);
}

LightSample AreaLight::sample(const vec3& ref, vec2 u) const {
    LightSample s;
    const vec2 b = square_to_triangle(u);
    const SurfacePoint sp = surface_point(v0_, v1_, v2_, b.x, b.y);
    const vec3 to = sp.p - ref;
    const float r2 = glm::dot(to, to);
    if (!(r2 > 0.0f))
        return s;
    s.wi = to / std::sqrt(r2);
    const float cos_l = std::abs(glm::dot(s.wi, n_));
    if (!(cos_l > 0.0f))
        return s;
    s.li = emitted(-s.wi);
    if (is_black(s.li))
        return s;
    s.pdf = r2 / (cos_l * area_);
    s.target = offset_ray_origin(sp, n_, -s.wi);
    return s;
}

float AreaLight::pdf(const vec3& ref, const vec3& p_light, const vec3& wi) const {
    const vec3 to = p_light - ref;
    const float cos_l = std::abs(glm::dot(wi, n_));
    if (!(cos_l > 0.0f) || is_black(emitted(-wi)))
        return 0.0f;
    return glm::dot(to, to) / (cos_l * area_);
}

float AreaLight::power(float) const {
    return (double_sided_ ? 2.0f : 1.0f) * kPi * area_ * luminance(radiance_);
}

}  // namespace fsdiff
