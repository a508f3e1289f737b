// The building of the edge-connection and light-path tests, for
// test::SceneBuilder.
#pragma once

#include <memory>

#include "tests/support/scene_builder.h"

namespace fsdiff::test {

/// A black, diffracting 20 x 15 x 10 m building: x in [-10, 10], y in
/// [0, 15], z in [-5, 5] (m). Returns its material.
inline int add_black_building(SceneBuilder& b) {
    const int wall = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(wall);
    b.box_solid(vec3(-10, 0, -5), vec3(10, 15, 5), wall);
    return wall;
}

/// A ground under it (grey, 0.5, unless `ground_bsdf` is given) and a camera
/// looking down on the ground behind its front-left corner, with a beam so
/// wide (lambda = 1 m, sigma = 1 lambda) that a camera's own paths converge
/// in the corner's shadow.
inline void add_corner_view(SceneBuilder& b, std::unique_ptr<Bsdf> ground_bsdf = nullptr) {
    const int ground =
        b.material(ground_bsdf ? std::move(ground_bsdf) : make_lambert(Spectrum(0.5f)));
    b.quad(vec3(-60, 0, -60), vec3(0, 0, 120), vec3(120, 0, 0), ground);
    b.perspective_camera(vec3(-14, 20, 12), vec3(0, -1, 0), vec3(0, 0, -1), 0.5f);
    b.data().defaults.diffraction.wavelength_m = 1.0;
    b.data().defaults.diffraction.sigma_wavelengths = 1.0;
}

/// Two parallel black, diffracting walls 40 m wide and 8 m high, 12 m
/// apart (z in [-0.1, 0.1] and [11.9, 12.1]), on a black ground, and a 1 m
/// cell behind both at 1.5 m height (z = 40), irradiance plane "map"; a
/// beam so wide (lambda = 1 m, sigma = 1 lambda) that the cell's own paths
/// converge at second order, and lobes built from 2 m on. A double knife
/// edge: the walls are farther apart than a lobe's capsule (3 R_f = 9 m).
inline void add_two_walls(SceneBuilder& b) {
    const int black = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(black);
    b.box_solid(vec3(-20, 0, -0.1f), vec3(20, 8, 0.1f), black);
    b.box_solid(vec3(-20, 0, 11.9f), vec3(20, 8, 12.1f), black);
    b.quad(vec3(-60, 0, -60), vec3(0, 0, 120), vec3(120, 0, 0),
           b.material(make_lambert(Spectrum(0.0f))));
    b.irradiance_plane("map", {0, 1.5, 40}, {0, 1, 0}, {0, 0, -1}, {8, 8}, {1, 1});
    b.data().defaults.diffraction.wavelength_m = 1.0;
    b.data().defaults.diffraction.sigma_wavelengths = 1.0;
    b.data().defaults.diffraction.far_field_wavelengths = 2.0;
}

}  // namespace fsdiff::test
