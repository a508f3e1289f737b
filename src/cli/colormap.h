// The dB preview of `fsdiff pattern`: a scalar image in decibels through a
// colour map whose brightness rises monotonically, with a labelled colour bar.
#pragma once

#include <string>

#include "core/math.h"
#include "fsdiff/image.h"

namespace fsdiff::cli {

/// A range of 10 log10(value) in dB; lo < hi.
struct DbRange {
    double lo = -60, hi = 0;
};

/// "LO,HI" with LO < HI; throws fsdiff::Error (Usage) naming `option`.
DbRange parse_db_range(const std::string& option, const std::string& text);

/// Cubehelix (D. A. Green 2011, Bull. Astr. Soc. India 39, 289) with start
/// 0.5, rotations -1.5, hue 1, gamma 1 (matplotlib's defaults): display
/// (sRGB-encoded) RGB in [0, 1] from black at x = 0 to white at x = 1, its
/// brightness monotonic, so a grey-scale print keeps the order of levels.
glm::dvec3 cubehelix(double x);

/// [peak - 60 dB, peak], peak the largest 10 log10 of the channel-0 values;
/// [-60, 0] when every value is zero (there is no peak to refer to).
DbRange default_db_range(const Image& values);

/// The preview of a one-channel image of values >= 0: 10 log10(value)
/// mapped from [lo, hi] onto the colour map (at or below lo: black; above
/// hi: white). With extent > 0 the image is a square lobe plot over xi in
/// [-extent, extent]^2 (pixel centres as in lobe_report.h) and pixels whose
/// centre has |xi| >= 1 are a grey checkerboard (not propagating); with
/// extent = 0 it is any map (an irradiance plane). Each pixel becomes an
/// s x s block, s = ceil(256 / max(width, height)), so small grids stay
/// readable; a colour bar on the right is labelled in dB
/// every 1, 2 or 5 x 10^n dB. Linear-light RGB, for write_png_file (which
/// sRGB-encodes).
Image db_preview(const Image& values, double extent, const DbRange& range);

}  // namespace fsdiff::cli
