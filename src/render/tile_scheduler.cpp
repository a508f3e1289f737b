#include "render/tile_scheduler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/pixel_positions.h"

namespace fsdiff {

namespace {

constexpr int kTileSize = 16;
constexpr std::size_t kTilePixels = kTileSize * kTileSize;

// Work items: every tile, and for small images every tile's samples cut into
// `chunks` ranges, so that a radio map of a few cells still keeps every
// thread busy. At 64 tiles and more there is one chunk, and each pixel's
// samples are one sum in sample order.
constexpr int kMinWorkItems = 64;

int sample_chunks(int tile_count, int spp) {
    return std::clamp((kMinWorkItems + tile_count - 1) / tile_count, 1, spp);
}

// Pixel (x, y) plus an offset in [0, 1)^2, kept inside the pixel: in float,
// x + 0.99999994 rounds to x + 1 from x = 2 on.
vec2 inside_pixel(int x, int y, vec2 offset) {
    const auto below = [](int i, float o) {
        const float f = static_cast<float>(i);
        return std::min(f + o, std::nextafter(f + 1.0f, f));
    };
    return {below(x, offset.x), below(y, offset.y)};
}

// The tiles of an image and what each renders.
struct TileGrid {
    const PixelEstimator& estimate;
    std::uint64_t seed;
    int width, height, tiles_x;

    int x0(int tile) const { return (tile % tiles_x) * kTileSize; }
    int y0(int tile) const { return (tile / tiles_x) * kTileSize; }

    // The sum of each pixel's samples [s0, s1) of one tile, in sample order,
    // into sums[(y - y0) * kTileSize + (x - x0)]. False, leaving the tile
    // unfinished, when a stop is requested (checked before every pixel, so
    // Ctrl-C is seen within one pixel's samples).
    bool render(int tile, int s0, int s1, dvec3* sums, WorkCounters& counters,
                RenderProgress& progress) const {
        const int tx = x0(tile), ty = y0(tile);
        const int x1 = std::min(tx + kTileSize, width), y1 = std::min(ty + kTileSize, height);
        for (int y = ty; y < y1; ++y)
            for (int x = tx; x < x1; ++x) {
                if (progress.stop_requested())
                    return false;
                const auto pixel =
                    static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) + x;
                dvec3 sum(0.0);
                const glm::dvec2 shift = pixel_shift(seed, pixel);
                const glm::dvec3 choice = shift3(seed, pixel, kChoiceShiftStream);
                const glm::dvec3 relay = shift3(seed, pixel, kRelayShiftStream);
                const glm::dvec3 lit = shift3(seed, pixel, kLitPointShiftStream);
                for (int s = s0; s < s1; ++s) {
                    const auto index = static_cast<std::uint64_t>(s);
                    Rng rng = Rng::for_sample(seed, pixel, index);
                    PixelSample sample;
                    sample.raster = inside_pixel(x, y, pixel_offset(shift, index));
                    sample.choice = sequence3(choice, kChoiceSteps, index);
                    sample.relay = sequence3(relay, kRelaySteps, index);
                    sample.lit_shift = lit;
                    sample.index = index;
                    const Spectrum l = estimate(sample, rng, counters);
                    if (is_finite(l)) {
                        sum += dvec3(l);
                        counters.sample_max = std::max(counters.sample_max, channel_mean(l));
                    } else
                        ++counters.invalid;
                }
                sums[(y - ty) * kTileSize + (x - tx)] = sum;
                counters.samples += static_cast<std::uint64_t>(s1 - s0);
            }
        return true;
    }

    // The mean of a tile's pixels from its chunks' sums (`chunks` blocks of
    // kTilePixels), added in chunk order.
    void write(int tile, const dvec3* chunk_sums, int chunks, int spp, Film& film) const {
        const int tx = x0(tile), ty = y0(tile);
        for (int y = ty; y < std::min(ty + kTileSize, height); ++y)
            for (int x = tx; x < std::min(tx + kTileSize, width); ++x) {
                const auto local = static_cast<std::size_t>((y - ty) * kTileSize + (x - tx));
                dvec3 sum = chunk_sums[local];
                for (int c = 1; c < chunks; ++c)
                    sum += chunk_sums[kTilePixels * static_cast<std::size_t>(c) + local];
                film.set(x, y, sum / static_cast<double>(spp));
            }
    }
};

}  // namespace

bool render_tiles(const PixelEstimator& estimate, std::uint64_t seed, int spp, Film& film,
                  RenderProgress& progress) {
    const int width = film.width(), height = film.height();
    const int tiles_x = (width + kTileSize - 1) / kTileSize;
    const int tile_count = tiles_x * ((height + kTileSize - 1) / kTileSize);
    const int chunks = sample_chunks(tile_count, spp);
    const TileGrid grid{estimate, seed, width, height, tiles_x};
    // With several chunks, every (tile, chunk) has its own sums (fewer
    // than 64 tiles: at most 64 x 256 pixels' worth).
    std::vector<dvec3> chunk_sums(
        chunks > 1 ? static_cast<std::size_t>(tile_count * chunks) * kTilePixels : 0);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tile_count * chunks, 1),
        [&](const tbb::blocked_range<int>& range) {
            for (int item = range.begin(); item != range.end(); ++item) {
                const int tile = item / chunks, chunk = item % chunks;
                const int s0 = static_cast<int>(static_cast<long long>(spp) * chunk / chunks);
                const int s1 = static_cast<int>(static_cast<long long>(spp) * (chunk + 1) / chunks);
                std::array<dvec3, kTilePixels> own{};
                dvec3* sums =
                    chunks > 1 ? chunk_sums.data() +
                                     (static_cast<std::size_t>(tile) * chunks + chunk) * kTilePixels
                               : own.data();
                WorkCounters counters;
                if (!grid.render(tile, s0, s1, sums, counters, progress)) {
                    progress.stop();
                    return;
                }
                if (chunks == 1)
                    grid.write(tile, own.data(), 1, spp, film);
                progress.finished(counters);
            }
        },
        tbb::simple_partitioner());
    if (progress.stopped())
        return false;
    if (chunks > 1)
        for (int tile = 0; tile < tile_count; ++tile)
            grid.write(tile,
                       chunk_sums.data() + static_cast<std::size_t>(tile) * chunks * kTilePixels,
                       chunks, spp, film);
    return true;
}

}  // namespace fsdiff
