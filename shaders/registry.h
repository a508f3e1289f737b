// Builds the shader for a material. Every shader is one file in shaders/
// that defines its glTF rule (a ShaderRule: which material parameters it
// takes, and how it is built from them); registry.cpp lists the rules, one
// line each, in the order they are tried.
//
// Mapping from glTF metallic-roughness (docs/SCENE_FORMAT.md, "Materials"):
//  - transmission > 0            -> smooth dielectric with the material's ior,
//                                   transmission tinted by baseColor (the
//                                   transmission fraction and roughness are
//                                   not modelled: it is all glass)
//  - else metallic == 0          -> lambert(baseColor) (no 4 % specular
//                                   coat, unlike glTF's reference model)
//  - else metallic == 1          -> conductor(F0 = baseColor, alpha = roughness^2;
//                                   roughness <= 0.01 is a perfect mirror)
//  - else                        -> mix: lambert with weight 1 - metallic,
//                                   conductor with weight metallic
#pragma once

#include <memory>

#include "shaders/bsdf.h"

namespace fsdiff {

struct MaterialParams {
    Spectrum base_color{0.8f};
    float metallic = 0.0f;      ///< [0, 1]
    float roughness = 1.0f;     ///< perceptual roughness [0, 1]; GGX alpha = roughness^2
    float transmission = 0.0f;  ///< [0, 1] (KHR_materials_transmission)
    float ior = 1.5f;           ///< (KHR_materials_ior), > 0
};

/// One shader's part of the glTF mapping above.
struct ShaderRule {
    const char* name;                                      ///< Bsdf::name() of what it makes
    bool (*accepts)(const MaterialParams&);                ///< does it model these parameters?
    std::unique_ptr<Bsdf> (*make)(const MaterialParams&);  ///< build it (only if accepted)
};

/// The shader of the first rule (registry.cpp's order) that accepts `params`.
std::unique_ptr<Bsdf> make_bsdf(const MaterialParams& params);

/// GGX alpha of glTF's perceptual roughness: roughness^2, clamped to [0, 1].
inline float ggx_alpha(const MaterialParams& params) {
    return sqr(clamp01(params.roughness));
}

// The individual models, for tests and for programs that build scenes in C++.
std::unique_ptr<Bsdf> make_lambert(const Spectrum& albedo);
/// Schlick Fresnel with reflectance f0 at normal incidence; GGX with
/// visible-normal sampling; alpha <= 1e-4 gives a perfect mirror (delta).
std::unique_ptr<Bsdf> make_conductor(const Spectrum& f0, float alpha);
/// Smooth interface with relative index of refraction eta (inside/outside),
/// tinted by `tint` on transmission.
std::unique_ptr<Bsdf> make_dielectric(float eta, const Spectrum& tint);
/// weight_b in [0, 1]: probability of component b (fsdiff::Error outside).
std::unique_ptr<Bsdf> make_mix(std::unique_ptr<Bsdf> a, std::unique_ptr<Bsdf> b, float weight_b);

}  // namespace fsdiff
