// What `fsdiff pattern` computes from a lobe: its values on a grid of
// directions and the JSON description (its integral: disk_integral.h).
//
// All values are g_xi = |psi_hat|^2 / P_A per unit xi-area (dimensionless;
// diffraction/lobe.h), xi the direction cosines in the lobe frame (t, b, d).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "cli/disk_integral.h"
#include "diffraction/lobe.h"
#include "fsdiff/image.h"

namespace fsdiff::cli {

/// Centre of pixel (i, j) of the N x N grid over xi in [-E, E]^2: i runs
/// along t, j downwards along b (row 0 is xi_y = +E, as an image's top row).
glm::dvec2 pixel_xi(int i, int j, double extent, int res);

/// g_xi at every pixel centre, one float channel "Y"; 0 where |xi| >= 1.
Image lobe_image(const diffraction::Lobe& lobe, double extent, int res);

/// What the JSON records besides the lobe itself.
struct PatternMeta {
    std::string scene;
    glm::dvec3 point{0.0}, dir{0.0};  ///< world, m; unit direction
    double wavelength_m = 0, sigma_m = 0;
    double extent = 0;
    int res = 0;
    std::size_t footprint_triangles = 0;
    double peak_g = 0;  ///< largest pixel value
    std::optional<DiskIntegral> integral;
    std::optional<std::pair<double, double>> preview_db_range;
    std::uint64_t samples = 0, seed = 0;
};

/// The --json object (keys documented in README.md, `fsdiff pattern`).
nlohmann::ordered_json lobe_json(const diffraction::Lobe& lobe, const PatternMeta& meta);

}  // namespace fsdiff::cli
