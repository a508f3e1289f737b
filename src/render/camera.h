// Cameras: glTF perspective and orthographic projections.
//
// Frame convention (glTF): in the camera's local frame the view direction is
// -Z, up is +Y, right is +X; `to_world` maps that frame to the world
// (rotation and translation; any node scale is removed at load).
// Raster coordinates: (0, 0) is the top-left corner of the image, x to the
// right, y down, one unit per pixel.
#pragma once

#include <optional>
#include <string>

#include "core/math.h"

namespace fsdiff {

struct CameraDesc {
    std::string name;       ///< the camera's name (else its node's, else "cameras[i]")
    std::string node_name;  ///< the node that holds it; --camera matches either name
    bool orthographic = false;
    float yfov = 0.8f;               ///< perspective: vertical field of view, radians
    float aspect = 0.0f;             ///< perspective: width/height from the file, 0 if absent
    float xmag = 1.0f, ymag = 1.0f;  ///< orthographic: half width/height of the view, m
    float znear = 0.0f;              ///< rays start this far along the view axis, m
    mat4 to_world{1.0f};

    /// Width/height the camera was designed for (used for the default resolution).
    float natural_aspect() const;
};

struct CameraRay {
    vec3 o, d;  // d unit
};

/// How a point of the scene is seen by the camera (Camera::connect): the
/// light-path strategy's connection of a vertex to the lens (pbrt's
/// Camera::SampleWi for a pinhole).
struct CameraConnection {
    vec2 raster{0.0f};  ///< where the point lands on the image
    vec3 w{0.0f};       ///< unit direction from the point towards the camera
    vec3 target{0.0f};  ///< the start of the camera ray through the point (world, m)
    /// The pixel's importance times the geometry of the connection:
    /// W cos(theta_c) / r^2 = 1 / (A_pix cos^3(theta_c) r^2) for a
    /// perspective camera (A_pix the pixel's area on the image plane at
    /// unit distance, theta_c the angle to the view axis, r the distance,
    /// m), 1 / A_pix for an orthographic one (A_pix in m^2). A vertex
    /// scattering power P (W) with "BSDF times cosine towards the camera"
    /// f (sr^-1) adds P f importance to the pixel's radiance.
    float importance = 0.0f;
};

class Camera {
  public:
    /// The image aspect is width/height: perspective cameras keep yfov and
    /// widen or narrow horizontally; orthographic cameras keep ymag.
    Camera(const CameraDesc& desc, int width, int height);
    CameraRay generate(vec2 raster) const;
    /// The connection of world point `x` to the camera; false when x lies
    /// outside the image or nearer than znear along the view axis.
    bool connect(const vec3& x, CameraConnection& out) const;
    /// The pinhole of a perspective camera (world, m), where every
    /// connection's direction points; empty for an orthographic camera.
    std::optional<vec3> pinhole() const {
        return desc_.orthographic ? std::nullopt : std::optional<vec3>(origin_);
    }

  private:
    CameraDesc desc_;
    int width_, height_;
    float tan_half_y_, tan_half_x_;
    float half_w_, half_h_;
    vec3 origin_, right_, up_, forward_;
};

}  // namespace fsdiff
