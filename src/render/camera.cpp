#include "render/camera.h"

namespace fsdiff {

float CameraDesc::natural_aspect() const {
    if (orthographic)
        return ymag > 0.0f ? xmag / ymag : 1.0f;
    return aspect > 0.0f ? aspect : 4.0f / 3.0f;
}

Camera::Camera(const CameraDesc& desc, int width, int height)
    : desc_(desc), width_(width), height_(height) {
    const float image_aspect = static_cast<float>(width) / static_cast<float>(height);
    tan_half_y_ = std::tan(0.5f * desc.yfov);
    tan_half_x_ = tan_half_y_ * image_aspect;
    half_h_ = desc.ymag;
    half_w_ = desc.ymag * image_aspect;
    origin_ = vec3(desc.to_world * vec4(0, 0, 0, 1));
    right_ = glm::normalize(vec3(desc.to_world * vec4(1, 0, 0, 0)));
    up_ = glm::normalize(vec3(desc.to_world * vec4(0, 1, 0, 0)));
    forward_ = glm::normalize(vec3(desc.to_world * vec4(0, 0, -1, 0)));
}

CameraRay Camera::generate(vec2 raster) const {
    const float sx = 2.0f * raster.x / static_cast<float>(width_) - 1.0f;
    const float sy = 1.0f - 2.0f * raster.y / static_cast<float>(height_);
    CameraRay ray;
    if (desc_.orthographic) {
        ray.o = origin_ + right_ * (sx * half_w_) + up_ * (sy * half_h_) + forward_ * desc_.znear;
        ray.d = forward_;
    } else {
        const vec3 d = right_ * (sx * tan_half_x_) + up_ * (sy * tan_half_y_) + forward_;
        // znear is measured along the view axis, and d has unit length along it.
        ray.o = origin_ + d * desc_.znear;
        ray.d = glm::normalize(d);
    }
    return ray;
}

}  // namespace fsdiff
