// Linear blend of two BSDFs: f = (1 - w) f_a + w f_b.
//
// Sampling picks b with probability w (one-sample MIS with the balance
// heuristic, in effect): a non-delta sample is weighted by the *mixture*
// eval / pdf, so its variance does not depend on which component drew it and
// no component's pdf needs to cover the other's lobe. A delta sample keeps the
// component's weight: the mixture's discrete reflectance w R and probability
// w p have the same ratio R / p.
#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "fsdiff/error.h"
#include "shaders/bsdf.h"
#include "shaders/registry.h"

namespace fsdiff {
namespace {

// Largest float below 1: the remapped uc must stay in [0, 1).
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

class Mix final : public Bsdf {
  public:
    Mix(std::unique_ptr<Bsdf> a, std::unique_ptr<Bsdf> b, float weight_b)
        : a_(std::move(a)), b_(std::move(b)), w_(weight_b) {}

    Spectrum eval(const vec3& wo, const vec3& wi) const override {
        return (1.0f - w_) * a_->eval(wo, wi) + w_ * b_->eval(wo, wi);
    }

    float pdf(const vec3& wo, const vec3& wi) const override {
        return (1.0f - w_) * a_->pdf(wo, wi) + w_ * b_->pdf(wo, wi);
    }

    std::optional<BsdfSample> sample(const vec3& wo, vec2 u, float uc) const override {
        const bool pick_b = uc < w_;
        const float p_pick = pick_b ? w_ : 1.0f - w_;
        // Reuse the part of uc below (or above) the threshold: it is uniform
        // on its sub-interval and independent of the choice just made.
        const float uc_rest =
            std::min(pick_b ? uc / w_ : (uc - w_) / (1.0f - w_), kOneMinusEpsilon);
        std::optional<BsdfSample> s = (pick_b ? b_ : a_)->sample(wo, u, uc_rest);
        if (!s)
            return std::nullopt;
        if (s->delta) {
            s->pdf *= p_pick;
            return s;
        }
        const float density = pdf(wo, s->wi);
        if (!(density > 0.0f))
            return std::nullopt;
        s->weight = eval(wo, s->wi) / density;
        s->pdf = density;
        return s;
    }

    unsigned flags() const override { return a_->flags() | b_->flags(); }
    float reflectance_hint() const override {
        return std::max(a_->reflectance_hint(), b_->reflectance_hint());
    }
    std::string name() const override { return "mix"; }

  private:
    std::unique_ptr<Bsdf> a_, b_;
    float w_;
};

}  // namespace

std::unique_ptr<Bsdf> make_mix(std::unique_ptr<Bsdf> a, std::unique_ptr<Bsdf> b, float weight_b) {
    if (!a || !b)
        throw Error(Error::Kind::Usage, "mix: both components are required");
    // The endpoints are harmless (that branch is never taken), so accept [0, 1].
    if (!(weight_b >= 0.0f && weight_b <= 1.0f)) {
        throw Error(Error::Kind::Input,
                    "mix: weight must be in [0, 1], got " + std::to_string(weight_b));
    }
    return std::make_unique<Mix>(std::move(a), std::move(b), weight_b);
}

// glTF: a partly metallic material (0 < metallic < 1) without transmission:
// lambert with weight 1 - metallic, conductor with weight metallic.
extern const ShaderRule kMixRule = {
    "mix",
    [](const MaterialParams& p) {
        return p.transmission <= 0.0f && p.metallic > 0.0f && p.metallic < 1.0f;
    },
    [](const MaterialParams& p) {
        return make_mix(make_lambert(p.base_color), make_conductor(p.base_color, ggx_alpha(p)),
                        p.metallic);
    }};

}  // namespace fsdiff
