// The dB preview of a scalar image (a lobe of `fsdiff pattern`, an
// irradiance plane of `fsdiff render`): 10 log10(value) through a colour
// map whose brightness rises monotonically, with a labelled colour bar.
#pragma once

#include "fsdiff/image.h"

namespace fsdiff {

/// A range of 10 log10(value) in dB; lo < hi.
struct DbRange {
    double lo = -60, hi = 0;
};

/// The largest channel-0 value of `values`; 0 when none is > 0.
double peak_value(const Image& values);

/// [peak - 60 dB, peak], peak = 10 log10(peak_value(values)); [-60, 0]
/// when every value is zero (there is no peak to refer to).
DbRange default_db_range(const Image& values);

/// The preview of a one-channel image of values >= 0: 10 log10(value)
/// mapped from [lo, hi] onto cubehelix (D. A. Green 2011, Bull. Astr. Soc.
/// India 39, 289; matplotlib's defaults: black at lo or below, white above
/// hi, its brightness monotonic, so a grey-scale print keeps the order of
/// levels). With extent > 0 the image is a square lobe plot over xi in
/// [-extent, extent]^2 (pixel centres: pattern_pixel_xi, fsdiff/pattern.h)
/// and pixels whose centre has |xi| >= 1 are a grey checkerboard (not
/// propagating); with extent = 0 it is any map (an irradiance plane). Each
/// pixel becomes an s x s block, s = ceil(256 / max(width, height)), so
/// small grids stay readable; a colour bar on the right is labelled in dB
/// every 1, 2 or 5 x 10^n dB. Linear-light RGB, for write_png_file (which
/// sRGB-encodes).
Image db_preview(const Image& values, double extent, const DbRange& range);

}  // namespace fsdiff
