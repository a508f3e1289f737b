// Cameras: glTF perspective and orthographic projections.
//
// Frame convention (glTF): in the camera's local frame the view direction is
// -Z, up is +Y, right is +X; `to_world` maps that frame to the world
// (rotation and translation; any node scale is removed at load).
// Raster coordinates: (0, 0) is the top-left corner of the image, x to the
// right, y down, one unit per pixel.
#pragma once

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

class Camera {
  public:
    /// The image aspect is width/height: perspective cameras keep yfov and
    /// widen or narrow horizontally; orthographic cameras keep ymag.
    Camera(const CameraDesc& desc, int width, int height);
    CameraRay generate(vec2 raster) const;

  private:
    CameraDesc desc_;
    int width_, height_;
    float tan_half_y_, tan_half_x_;
    float half_w_, half_h_;
    vec3 origin_, right_, up_, forward_;
};

}  // namespace fsdiff
