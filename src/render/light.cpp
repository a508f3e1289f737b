#include "render/light.h"

#include "core/frame.h"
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
    EmissionSample sample_emission(vec2, vec2 u, const vec3&, float) const override {
        // Uniform on the sphere: density 1 / (4 pi) per unit solid angle.
        return {p_, square_to_uniform_sphere(u), 4.0f * kPi * intensity_};
    }
    float emission_direction_pdf(const vec3&) const override { return 1.0f / (4.0f * kPi); }
    float power(float) const override { return 4.0f * kPi * luminance(intensity_); }
    bool is_delta() const override { return true; }
    LightAnchor anchor() const override { return {p_, vec3(0.0f), false}; }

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
    EmissionSample sample_emission(vec2, vec2 u, const vec3&, float) const override {
        // Uniform in the outer cone: density 1 / (2 pi (1 - cos_outer)).
        const float cos_t = 1.0f - u.x * (1.0f - cos_outer_);
        const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
        const float phi = 2.0f * kPi * u.y;
        const vec3 local(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
        const vec3 d = glm::normalize(Frame(axis_).to_world(local));
        const float solid_angle = 2.0f * kPi * (1.0f - cos_outer_);
        return {p_, d, intensity_ * (falloff(cos_t) * solid_angle)};
    }
    float emission_direction_pdf(const vec3& d) const override {
        return glm::dot(d, axis_) > cos_outer_ ? 1.0f / (2.0f * kPi * (1.0f - cos_outer_)) : 0.0f;
    }
    float power(float) const override {
        // Exact: full intensity inside the inner cone, and the squared ramp
        // integrates to a third of the band between the cones.
        return 2.0f * kPi * ((1.0f - cos_inner_) + (cos_inner_ - cos_outer_) / 3.0f) *
               luminance(intensity_);
    }
    bool is_delta() const override { return true; }
    LightAnchor anchor() const override { return {p_, vec3(0.0f), false}; }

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
    EmissionSample sample_emission(vec2 u, vec2, const vec3& center, float radius) const override {
        // Uniform on the disc of radius r facing the light, a radius behind
        // the bounding sphere: density 1 / (pi r^2) per unit area.
        const Frame f(dir_);
        const vec2 q = square_to_disk(u) * radius;
        const vec3 o = center - radius * dir_ + q.x * f.s + q.y * f.t;
        return {o, dir_, e_ * (kPi * radius * radius)};
    }
    float emission_direction_pdf(const vec3&) const override { return 0.0f; }
    float power(float scene_radius) const override {
        return kPi * scene_radius * scene_radius * luminance(e_);
    }
    bool is_delta() const override { return true; }
    LightAnchor anchor() const override { return {vec3(0.0f), dir_, true}; }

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

EmissionSample AreaLight::sample_emission(vec2 u_position, vec2 u_direction, const vec3&,
                                          float) const {
    // A point uniform on the triangle (density 1 / A), a cosine-distributed
    // direction on the emitting side (density cos / pi), either side with
    // probability 1/2 when double-sided: power = L cos / (densities) = pi A L
    // (times 2 for two sides).
    const vec2 b = square_to_triangle(u_position);
    const SurfacePoint sp = surface_point(v0_, v1_, v2_, b.x, b.y);
    vec2 ud = u_direction;
    float side = 1.0f, sides = 1.0f;
    if (double_sided_) {
        sides = 2.0f;
        side = ud.x < 0.5f ? 1.0f : -1.0f;
        ud.x = ud.x < 0.5f ? 2.0f * ud.x : 2.0f * ud.x - 1.0f;
    }
    const vec3 n = side * n_;
    const vec3 d = glm::normalize(Frame(n).to_world(square_to_cosine_hemisphere(ud)));
    return {offset_ray_origin(sp, n_, d), d, radiance_ * (kPi * area_ * sides)};
}

float AreaLight::power(float) const {
    return (double_sided_ ? 2.0f : 1.0f) * kPi * area_ * luminance(radiance_);
}

}  // namespace fsdiff
