// A float image with named channels and string metadata.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fsdiff {

/// Row-major float image; row 0 is the top of the picture. Pixel (x, y),
/// channel c is at pixels[(y * width + x) * channels + c]. For camera
/// renders the channels are "R", "G", "B" and the unit is radiance
/// (W m^-2 sr^-1, linear).
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::string> channel_names;
    std::vector<float> pixels;
    /// Key/value pairs written as EXR header attributes (e.g. "fsdiff:spp").
    std::vector<std::pair<std::string, std::string>> metadata;

    int channels() const { return static_cast<int>(channel_names.size()); }
    float& at(int x, int y, int c) {
        return pixels[(static_cast<std::size_t>(y) * width + x) * channels() + c];
    }
    float at(int x, int y, int c) const {
        return pixels[(static_cast<std::size_t>(y) * width + x) * channels() + c];
    }
};

}  // namespace fsdiff
