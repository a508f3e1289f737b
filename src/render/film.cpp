#include "render/film.h"

#include <utility>

namespace fsdiff {

Film::Film(int width, int height, std::vector<std::string> channels) {
    image_.width = width;
    image_.height = height;
    image_.channel_names = std::move(channels);
    image_.pixels.assign(
        static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * image_.channels(),
        0.0f);
}

void Film::set(int x, int y, const dvec3& mean) {
    const std::size_t pixel = static_cast<std::size_t>(y) * static_cast<std::size_t>(width()) +
                              static_cast<std::size_t>(x);
    if (image_.channels() == 1) {
        image_.pixels[pixel] = static_cast<float>((mean.x + mean.y + mean.z) / 3.0);
        return;
    }
    for (int ch = 0; ch < 3; ++ch)
        image_.pixels[pixel * 3 + static_cast<std::size_t>(ch)] = static_cast<float>(mean[ch]);
}

double Film::mean() const {
    double sum = 0.0;
    for (const float v : image_.pixels)
        sum += static_cast<double>(v);
    return image_.pixels.empty() ? 0.0 : sum / static_cast<double>(image_.pixels.size());
}

void Film::set_all(const std::vector<double>& values) {
    for (std::size_t c = 0; c < values.size() && c < image_.pixels.size(); ++c)
        image_.pixels[c] = static_cast<float>(values[c]);
}

void Film::add_all(const std::vector<double>& values) {
    for (std::size_t c = 0; c < values.size() && c < image_.pixels.size(); ++c)
        image_.pixels[c] = static_cast<float>(static_cast<double>(image_.pixels[c]) + values[c]);
}

}  // namespace fsdiff
