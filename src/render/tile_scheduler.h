// The tile scheduler (pbrt's ImageTileIntegrator::Render): splits an image
// into 16x16-pixel tiles run by TBB and, for images of fewer than 64 tiles
// (small radio maps), each tile's samples into ranges that threads share.
//
// A pixel's samples lie at the points of a randomly shifted R2 sequence
// (core/pixel_positions.h), not at independent positions, and their
// connection numbers are a shifted R3 sequence.
//
// Determinism: each pixel sample draws from its own random stream (core/rng.h,
// seed, pixel index, sample index), its position from the pixel's shift and
// its index; a range's samples are summed in sample
// order by one thread and the ranges in range order; the cut into ranges
// depends on the image size and spp only, never on the thread count. So
// the image is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>

#include "core/math.h"
#include "core/pixel_positions.h"
#include "core/rng.h"
#include "render/film.h"
#include "render/render_progress.h"

namespace fsdiff {

/// One pixel sample (its raster position and connection numbers,
/// core/pixel_positions.h) with the sample's own stream; the counters are
/// the work item's.
using PixelEstimator =
    std::function<Spectrum(const PixelSample& sample, Rng& rng, WorkCounters& counters)>;

/// Writes the mean of `spp` samples of `estimate` into every pixel of
/// `film`. Call inside the task arena that bounds the threads. Returns
/// false, the film incomplete, when progress.stop_requested() turned true
/// (checked before every pixel).
bool render_tiles(const PixelEstimator& estimate, std::uint64_t seed, int spp, Film& film,
                  RenderProgress& progress);

}  // namespace fsdiff
