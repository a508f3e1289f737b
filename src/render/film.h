// The film: the image a sensor's estimates are written to, pixel by pixel,
// as the mean of each pixel's samples.
//
// Three channels hold R, G, B as estimated. One channel (an irradiance
// plane's E) holds the mean of the three estimated channels: lights are
// RGB, a radio or optics quantity is one number, and the estimator carries
// it in all three (the same power per channel for grey lights).
#pragma once

#include <string>
#include <vector>

#include "core/math.h"
#include "fsdiff/image.h"

namespace fsdiff {

class Film {
  public:
    Film(int width, int height, std::vector<std::string> channels);
    int width() const { return image_.width; }
    int height() const { return image_.height; }

    /// Pixel (x, y) from the mean of its samples, per estimated channel.
    void set(int x, int y, const dvec3& mean);
    /// Every pixel of a one-channel film at once, row-major (light tracing).
    void set_all(const std::vector<double>& values);
    /// Adds `values` (row-major, every channel of a pixel in turn) to the
    /// pixels: a camera's light paths on top of its own paths' means.
    void add_all(const std::vector<double>& values);

    /// The mean over pixels and channels (0 for an empty film).
    double mean() const;

    /// The image, for metadata; take() hands it over when the render is done.
    Image& image() { return image_; }
    Image take() { return std::move(image_); }

  private:
    Image image_;
};

}  // namespace fsdiff
