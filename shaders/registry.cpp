// Material parameters -> shader, following the mapping documented in
// registry.h. The individual make_* functions live in their shader's file.
#include "shaders/registry.h"

namespace fsdiff {

std::unique_ptr<Bsdf> make_bsdf(const MaterialParams& params) {
    // Any transmission makes the whole surface a smooth dielectric: the
    // mapping has no partial transmission and ignores roughness for it.
    if (params.transmission > 0.0f)
        return make_dielectric(params.ior, params.base_color);
    const float alpha = sqr(clamp01(params.roughness));
    if (params.metallic <= 0.0f)
        return make_lambert(params.base_color);
    if (params.metallic >= 1.0f)
        return make_conductor(params.base_color, alpha);
    return make_mix(make_lambert(params.base_color), make_conductor(params.base_color, alpha),
                    params.metallic);
}

}  // namespace fsdiff
