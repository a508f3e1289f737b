// Lambertian (ideal diffuse) reflector: f = albedo / pi on the side of the
// surface the viewer is on; no transmission. Two-sided: for wo.z < 0 the frame
// is mirrored, so the lower hemisphere behaves exactly like the upper one.
#include <string>

#include "core/warp.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"

namespace fsdiff {
namespace {

class Lambert final : public Bsdf {
  public:
    explicit Lambert(const Spectrum& albedo) : albedo_(albedo) {}

    Spectrum eval(const vec3& wo, const vec3& wi) const override {
        return albedo_ * (same_side_cos(wo, wi) * kInvPi);
    }

    float pdf(const vec3& wo, const vec3& wi) const override {
        return same_side_cos(wo, wi) * kInvPi;
    }

    std::optional<BsdfSample> sample(const vec3& wo, vec2 u, float /*uc*/) const override {
        // wo exactly in the tangent plane has no side; eval and pdf are 0 there too.
        if (wo.z == 0.0f)
            return std::nullopt;
        vec3 wi = square_to_cosine_hemisphere(u);
        // In float the disk point can round onto the unit circle, giving wi.z == 0:
        // pdf() is 0 there, so returning it would break weight == eval / pdf.
        if (!(wi.z > 0.0f))
            return std::nullopt;
        const float density = wi.z * kInvPi;
        if (wo.z < 0.0f)
            wi.z = -wi.z;
        // eval / pdf = (albedo cos / pi) / (cos / pi), exactly.
        return BsdfSample{wi, albedo_, density, false};
    }

    unsigned flags() const override { return kBsdfReflection | kBsdfDiffuse; }
    float reflectance_hint() const override { return max_component(albedo_); }
    std::string name() const override { return "lambert"; }

  private:
    // |cos theta_i| if wi lies strictly on the side of wo, else 0: an opaque
    // surface scatters nothing into the other side.
    static float same_side_cos(const vec3& wo, const vec3& wi) {
        if (wo.z > 0.0f && wi.z > 0.0f)
            return wi.z;
        if (wo.z < 0.0f && wi.z < 0.0f)
            return -wi.z;
        return 0.0f;
    }

    Spectrum albedo_;
};

}  // namespace

std::unique_ptr<Bsdf> make_lambert(const Spectrum& albedo) {
    return std::make_unique<Lambert>(albedo);
}

// glTF: a material with no metal and no transmission.
extern const ShaderRule kLambertRule = {
    "lambert", [](const MaterialParams& p) { return p.transmission <= 0.0f && p.metallic <= 0.0f; },
    [](const MaterialParams& p) { return make_lambert(p.base_color); }};

}  // namespace fsdiff
