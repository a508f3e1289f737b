// Rough conductor: Schlick Fresnel and an isotropic GGX (Trowbridge-Reitz)
// microfacet distribution, sampled through its distribution of visible
// normals (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
//
// Masking-shadowing: Smith *height-correlated* G2 = 1 / (1 + L(wo) + L(wi)),
// L the GGX Smith Lambda. It is symmetric in (wo, wi), so eval / |cos wi| is
// reciprocal, and G2 <= G1(wo), so every sample weight F G2 / G1(wo) is <= F.
//
// Every expression is written in terms of s(w) = sqrt(w.z^2 + alpha^2 (w.x^2 + w.y^2))
// instead of tan(theta): 1 + 2 L(w) = s(w) / w.z, so the 1/w.z factors cancel
// analytically and nothing divides by a vanishing cosine at grazing angles.
//
// alpha <= 1e-4 is treated as a perfect mirror (delta lobe): the GGX lobe is
// then narrower than float resolution of directions near the normal.
// Two-sided: for wo.z < 0 the frame is mirrored (z -> -z).
#include <cmath>
#include <string>

#include "fsdiff/error.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"

namespace fsdiff {
namespace {

constexpr float kMirrorAlpha = 1e-4f;

class Conductor final : public Bsdf {
  public:
    Conductor(const Spectrum& f0, float alpha) : f0_(f0), alpha_(alpha) {}

    Spectrum eval(const vec3& wo, const vec3& wi) const override {
        if (is_delta())
            return Spectrum(0.0f);
        vec3 o = wo, i = wi;
        if (!to_upper(o, i))
            return Spectrum(0.0f);
        vec3 h;
        if (!half_vector(o, i, h))
            return Spectrum(0.0f);
        const float so = stretched_length(o), si = stretched_length(i);
        // f cos_i = F D G2 / (4 o.z), with G2 = 2 o.z i.z / (o.z s_i + i.z s_o).
        const float denom = 2.0f * (o.z * si + i.z * so);
        if (!(denom > 0.0f))
            return Spectrum(0.0f);
        return fresnel(glm::dot(o, h)) * (ggx_d(h) * i.z / denom);
    }

    float pdf(const vec3& wo, const vec3& wi) const override {
        if (is_delta())
            return 0.0f;
        vec3 o = wo, i = wi;
        if (!to_upper(o, i))
            return 0.0f;
        vec3 h;
        if (!half_vector(o, i, h))
            return 0.0f;
        return reflected_vndf_pdf(o, h);
    }

    std::optional<BsdfSample> sample(const vec3& wo, vec2 u, float /*uc*/) const override {
        if (wo.z == 0.0f)
            return std::nullopt;
        const bool flip = wo.z < 0.0f;
        const vec3 o(wo.x, wo.y, std::abs(wo.z));
        if (is_delta()) {
            // Discrete reflectance F with probability 1.
            return BsdfSample{vec3(-wo.x, -wo.y, wo.z), fresnel(o.z), 1.0f, true};
        }
        const vec3 m = sample_visible_normal(o, u);
        const float om = glm::dot(o, m);
        vec3 i = 2.0f * om * m - o;
        // A visible normal can reflect wo below the horizon: that light would
        // scatter again among the microfacets, which single-scattering GGX
        // drops. Such samples are lost, so pdf() integrates to < 1.
        if (!(i.z > 0.0f) || !(om > 0.0f))
            return std::nullopt;
        const float so = stretched_length(o), si = stretched_length(i);
        // weight = eval / pdf = F G2 / G1(wo) = F i.z (o.z + s_o) / (o.z s_i + i.z s_o).
        const float denom = o.z * si + i.z * so;
        if (!(denom > 0.0f))
            return std::nullopt;
        const Spectrum weight = fresnel(om) * (i.z * (o.z + so) / denom);
        const float density = reflected_vndf_pdf(o, m);
        if (!(density > 0.0f))
            return std::nullopt;
        if (flip)
            i.z = -i.z;
        return BsdfSample{i, weight, density, false};
    }

    unsigned flags() const override {
        return kBsdfReflection | (alpha_ <= kMirrorAlpha ? kBsdfSpecular : kBsdfGlossy);
    }
    // Schlick's F rises to 1 only at grazing incidence.
    float reflectance_hint() const override { return max_component(f0_); }
    std::string name() const override { return "conductor"; }

  private:
    // Mirrors (o, i) so that o is in the upper hemisphere; false when there is
    // no reflection: o in the tangent plane or i not on o's side.
    static bool to_upper(vec3& o, vec3& i) {
        if (o.z < 0.0f) {
            o.z = -o.z;
            i.z = -i.z;
        }
        return o.z > 0.0f && i.z > 0.0f;
    }

    // Normalised o + i; false in the degenerate retro-grazing case o ~ -i,
    // where |o + i| underflows (eval is ~i.z ~ 0 there anyway).
    static bool half_vector(const vec3& o, const vec3& i, vec3& h) {
        h = o + i;
        const float len2 = glm::dot(h, h);
        if (!(len2 > 1e-30f))
            return false;
        h /= std::sqrt(len2);
        return true;
    }

    Spectrum fresnel(float cos_theta) const {
        const float c = clamp01(1.0f - cos_theta);
        const float c2 = c * c;
        return f0_ + (Spectrum(1.0f) - f0_) * (c2 * c2 * c);
    }

    // sqrt(z^2 + alpha^2 (x^2 + y^2)); see the file comment.
    float stretched_length(const vec3& w) const {
        return std::sqrt(w.z * w.z + alpha_ * alpha_ * (w.x * w.x + w.y * w.y));
    }

    // GGX normal distribution D(m) in sr^-1, normalised so that the integral
    // of D(m) m.z over the hemisphere is 1. Written without cos^4 / tan^2 so it
    // stays finite for m.z -> 0; for unit m and alpha <= 1, t is in [1, 1/alpha^2].
    float ggx_d(const vec3& m) const {
        const float a2 = alpha_ * alpha_;
        const float t = (m.x * m.x + m.y * m.y) / a2 + m.z * m.z;
        return 1.0f / (kPi * a2 * t * t);
    }

    // Solid-angle density of wi = reflect(o, m) when m ~ D_o(m) = G1(o) max(0, o.m) D(m) / o.z:
    // D_o(m) / (4 o.m) = G1(o) D(m) / (4 o.z) = D(m) / (2 (o.z + s_o)).
    float reflected_vndf_pdf(const vec3& o, const vec3& m) const {
        return ggx_d(m) / (2.0f * (o.z + stretched_length(o)));
    }

    // Heitz 2018: stretch o to the alpha = 1 configuration, where visible
    // normals are uniform over the projected hemisphere; sample that
    // projection as a disk whose far half is squashed by the projected
    // foreshortening, lift to the hemisphere and unstretch. o.z > 0.
    vec3 sample_visible_normal(const vec3& o, vec2 u) const {
        const vec3 v = glm::normalize(vec3(alpha_ * o.x, alpha_ * o.y, o.z));
        const float len2 = v.x * v.x + v.y * v.y;
        const vec3 t1 = len2 > 0.0f ? vec3(-v.y, v.x, 0.0f) / std::sqrt(len2) : vec3(1, 0, 0);
        const vec3 t2 = glm::cross(v, t1);
        const float r = std::sqrt(u.x);
        const float phi = 2.0f * kPi * u.y;
        const float p1 = r * std::cos(phi);
        const float s = 0.5f * (1.0f + v.z);
        const float p2 = (1.0f - s) * safe_sqrt(1.0f - p1 * p1) + s * (r * std::sin(phi));
        const vec3 n = p1 * t1 + p2 * t2 + safe_sqrt(1.0f - p1 * p1 - p2 * p2) * v;
        return glm::normalize(vec3(alpha_ * n.x, alpha_ * n.y, std::max(0.0f, n.z)));
    }

    Spectrum f0_;
    float alpha_;
};

}  // namespace

std::unique_ptr<Bsdf> make_conductor(const Spectrum& f0, float alpha) {
    if (!(alpha >= 0.0f) || !std::isfinite(alpha)) {
        throw Error(Error::Kind::Input,
                    "conductor: alpha must be finite and >= 0, got " + std::to_string(alpha));
    }
    return std::make_unique<Conductor>(f0, alpha);
}

// glTF: a fully metallic material without transmission.
extern const ShaderRule kConductorRule = {
    "conductor",
    [](const MaterialParams& p) { return p.transmission <= 0.0f && p.metallic >= 1.0f; },
    [](const MaterialParams& p) { return make_conductor(p.base_color, ggx_alpha(p)); }};

}  // namespace fsdiff
