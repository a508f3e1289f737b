// Smooth dielectric interface (glass, water): specular reflection and
// refraction weighted by the exact unpolarised Fresnel reflectance.
//
// Conventions: eta = n_inside / n_outside; the normal (+z) points outside,
// so wo.z >= 0 means the path arrives from outside. Not two-sided: the
// lower hemisphere is the inside of the object.
//
// Both lobes are deltas. sample() picks reflection with probability F (the
// discrete weight is F / F = 1) and refraction with 1 - F (weight
// tint (1 - F) / (1 - F) / eta_rel^2). eta_rel = n_t / n_i is the ratio of the
// medium the camera path enters to the one it leaves; 1 / eta_rel^2 is the
// change of radiance across the interface (L / n^2 is invariant), as the
// radiance at wo = (n_o / n_wi)^2 * radiance at wi. The sample reports eta_rel,
// so that importance transport can undo the factor (bsdf.h).
#include <cmath>
#include <string>

#include "fsdiff/error.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"

namespace fsdiff {
namespace {

/// Unpolarised Fresnel reflectance for light crossing from medium i into
/// medium t, eta_rel = n_t / n_i, cos_i >= 0 the cosine on the incident side.
/// Sets cos_t (>= 0) to the cosine of the refracted direction; returns 1 on
/// total internal reflection.
float fresnel_dielectric(float cos_i, float eta_rel, float& cos_t) {
    const float sin2_t = (1.0f - cos_i * cos_i) / (eta_rel * eta_rel);
    if (sin2_t >= 1.0f) {
        cos_t = 0.0f;
        return 1.0f;
    }
    cos_t = std::sqrt(1.0f - sin2_t);
    // Amplitude coefficients with both numerator and denominator divided by n_i.
    const float rs = (cos_i - eta_rel * cos_t) / (cos_i + eta_rel * cos_t);
    const float rp = (eta_rel * cos_i - cos_t) / (eta_rel * cos_i + cos_t);
    return 0.5f * (rs * rs + rp * rp);
}

class Dielectric final : public Bsdf {
  public:
    Dielectric(float eta, const Spectrum& tint) : eta_(eta), tint_(tint) {}

    Spectrum eval(const vec3&, const vec3&) const override { return Spectrum(0.0f); }
    float pdf(const vec3&, const vec3&) const override { return 0.0f; }

    std::optional<BsdfSample> sample(const vec3& wo, vec2 /*u*/, float uc) const override {
        const bool outside = wo.z >= 0.0f;
        const float eta_rel = outside ? eta_ : 1.0f / eta_;
        const float cos_i = std::abs(wo.z);
        float cos_t;
        const float f = fresnel_dielectric(cos_i, eta_rel, cos_t);
        if (uc < f) {
            return BsdfSample{vec3(-wo.x, -wo.y, wo.z), Spectrum(1.0f), f, true};
        }
        // Snell in vector form: the tangential part shrinks by 1 / eta_rel and
        // the normal part becomes cos_t on the far side of the interface.
        const float side = outside ? 1.0f : -1.0f;
        const vec3 wi = glm::normalize(vec3(-wo.x / eta_rel, -wo.y / eta_rel, -side * cos_t));
        return BsdfSample{wi, tint_ / (eta_rel * eta_rel), 1.0f - f, true, eta_rel};
    }

    unsigned flags() const override { return kBsdfReflection | kBsdfTransmission | kBsdfSpecular; }
    // Reflection and refraction together carry all of the light.
    float reflectance_hint() const override { return 1.0f; }
    std::string name() const override { return "dielectric"; }

  private:
    float eta_;
    Spectrum tint_;
};

}  // namespace

std::unique_ptr<Bsdf> make_dielectric(float eta, const Spectrum& tint) {
    if (!(eta > 0.0f) || !std::isfinite(eta)) {
        throw Error(Error::Kind::Input,
                    "dielectric: ior must be finite and > 0, got " + std::to_string(eta));
    }
    return std::make_unique<Dielectric>(eta, tint);
}

// glTF: any transmission makes the whole surface a smooth dielectric (the
// transmission fraction and roughness are not modelled).
extern const ShaderRule kDielectricRule = {
    "dielectric", [](const MaterialParams& p) { return p.transmission > 0.0f; },
    [](const MaterialParams& p) { return make_dielectric(p.ior, p.base_color); }};

}  // namespace fsdiff
