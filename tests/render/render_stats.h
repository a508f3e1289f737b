// Per-region statistics of rendered images, for statistical render tests.
#pragma once

#include "fsdiff/image.h"
#include "tests/support/stats.h"

namespace fsdiff::test {

/// Statistics of channel c over the pixels of [x0, x1) x [y0, y1): each
/// pixel value (a mean of spp independent samples) is one observation.
inline RunningStats region_stats(const Image& img, int x0, int y0, int x1, int y1, int c) {
    RunningStats s;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            s.add(img.at(x, y, c));
    return s;
}

}  // namespace fsdiff::test
