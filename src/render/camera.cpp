#include "render/camera.h"

#include <cmath>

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

bool Camera::connect(const vec3& x, CameraConnection& out) const {
    const vec3 v = x - origin_;
    const float axial = glm::dot(v, forward_);  // m along the view axis
    if (!(axial > desc_.znear))
        return false;
    const float along_x = glm::dot(v, right_), along_y = glm::dot(v, up_);
    float sx = 0.0f, sy = 0.0f;
    if (desc_.orthographic) {
        sx = along_x / half_w_;
        sy = along_y / half_h_;
        out.w = -forward_;
        out.target = x - forward_ * (axial - desc_.znear);
        out.importance =
            static_cast<float>(width_) * static_cast<float>(height_) / (4.0f * half_w_ * half_h_);
    } else {
        sx = along_x / (axial * tan_half_x_);
        sy = along_y / (axial * tan_half_y_);
        const float r2 = glm::dot(v, v);
        const float cos_c = axial / std::sqrt(r2);
        out.w = -v / std::sqrt(r2);
        out.target = origin_ + v * (desc_.znear / axial);
        const float pixel_area = 4.0f * tan_half_x_ * tan_half_y_ /
                                 (static_cast<float>(width_) * static_cast<float>(height_));
        out.importance = 1.0f / (pixel_area * cos_c * cos_c * cos_c * r2);
    }
    out.raster = vec2(0.5f * (sx + 1.0f) * static_cast<float>(width_),
                      0.5f * (1.0f - sy) * static_cast<float>(height_));
    return out.raster.x >= 0.0f && out.raster.x < static_cast<float>(width_) &&
           out.raster.y >= 0.0f && out.raster.y < static_cast<float>(height_) &&
           std::isfinite(out.importance);
}

}  // namespace fsdiff
