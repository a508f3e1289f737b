#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/math.h"
#include "fsdiff/pattern.h"
#include "fsdiff/preview.h"

namespace fsdiff {

namespace {

// 5 x 7 glyphs, one row per entry, bit 4 the leftmost column: the
// characters the colour bar's labels need.
struct Glyph {
    char c;
    std::array<unsigned char, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
};

double srgb_decode(double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// Writes a display (sRGB-encoded) colour as linear light.
void put(Image& img, int x, int y, const glm::dvec3& display) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height)
        return;
    for (int c = 0; c < 3; ++c)
        img.at(x, y, c) = static_cast<float>(srgb_decode(std::clamp(display[c], 0.0, 1.0)));
}

void fill(Image& img, int x0, int y0, int w, int h, const glm::dvec3& display) {
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x)
            put(img, x, y, display);
}

// Text with its top-left corner at (x, y), each font pixel scale x scale.
void draw_text(Image& img, int x, int y, const std::string& text, int scale,
               const glm::dvec3& display) {
    for (const char ch : text) {
        for (const Glyph& g : kFont)
            if (g.c == ch)
                for (int row = 0; row < 7; ++row)
                    for (int col = 0; col < 5; ++col)
                        if (g.rows[row] & (0x10 >> col))
                            fill(img, x + col * scale, y + row * scale, scale, scale, display);
        x += 6 * scale;  // unknown characters (a space) leave a gap
    }
}

double to_db(double v) {
    return v > 0.0 ? 10.0 * std::log10(v) : -HUGE_VAL;
}

// 1, 2 or 5 x 10^n dB, giving at most 7 intervals over the range.
double tick_step(double span) {
    const double base = std::pow(10.0, std::floor(std::log10(span / 7.0)));
    for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (span / (m * base) <= 7.0)
            return m * base;
    return 10.0 * base;
}

std::string label(double db, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f dB", decimals, std::abs(db) < 1e-12 ? 0.0 : db);
    return buf;
}

// Cubehelix with start 0.5, rotations -1.5, hue 1, gamma 1: display
// (sRGB-encoded) RGB in [0, 1] from black at x = 0 to white at x = 1.
glm::dvec3 cubehelix(double x) {
    x = std::clamp(x, 0.0, 1.0);
    const double start = 0.5, rotations = -1.5, hue = 1.0;
    const double amp = hue * x * (1.0 - x) / 2.0;
    const double phi = kTwoPiD * (start / 3.0 + rotations * x);
    const double c = std::cos(phi), s = std::sin(phi);
    return glm::clamp(glm::dvec3(x + amp * (-0.14861 * c + 1.78277 * s),
                                 x + amp * (-0.29227 * c - 0.90649 * s), x + amp * (1.97294 * c)),
                      0.0, 1.0);
}

}  // namespace

double peak_value(const Image& values) {
    double peak = 0.0;
    for (int y = 0; y < values.height; ++y)
        for (int x = 0; x < values.width; ++x)
            peak = std::max(peak, static_cast<double>(values.at(x, y, 0)));
    return peak;
}

DbRange default_db_range(const Image& values) {
    const double peak = peak_value(values);
    if (!(peak > 0.0))
        return {-60.0, 0.0};
    const double hi = to_db(peak);
    return {hi - 60.0, hi};
}

Image db_preview(const Image& values, double extent, const DbRange& range) {
    const int nx = values.width, ny = values.height;
    const int block = std::max(1, (256 + std::max(nx, ny) - 1) / std::max(nx, ny));
    const int plot_w = nx * block;
    const int plot = ny * block;                              // height: the bar's length
    const int scale = std::max(plot, plot_w) >= 512 ? 2 : 1;  // font and bar size
    const int margin = 8 * scale, bar_width = 16 * scale, tick = 4 * scale;

    const double step = tick_step(range.hi - range.lo);
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    // Multiples of the step inside the range (by index: no accumulated rounding).
    std::vector<double> ticks;
    for (double k = std::ceil(range.lo / step - 1e-9); k * step <= range.hi + 1e-9 * step; k += 1.0)
        ticks.push_back(k * step);
    std::size_t longest = 0;
    for (const double db : ticks)
        longest = std::max(longest, label(db, decimals).size());

    const int bar_x = margin + plot_w + margin;
    const int text_x = bar_x + bar_width + tick + 2 * scale;
    Image img;
    img.width = text_x + static_cast<int>(longest) * 6 * scale + margin;
    img.height = plot + 2 * margin;
    img.channel_names = {"R", "G", "B"};
    img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 1.0f);  // white

    const auto colour_of = [&](double db) {
        return cubehelix((db - range.lo) / (range.hi - range.lo));
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::array<double, 2> xi = pattern_pixel_xi(i, j, extent, nx);
            const bool evanescent = extent > 0.0 && xi[0] * xi[0] + xi[1] * xi[1] >= 1.0;
            const glm::dvec3 colour = colour_of(to_db(values.at(i, j, 0)));
            for (int y = 0; y < block; ++y)
                for (int x = 0; x < block; ++x) {
                    const int px = margin + i * block + x, py = margin + j * block + y;
                    if (evanescent) {
                        const bool dark = ((px / 8) + (py / 8)) % 2 == 0;
                        put(img, px, py, glm::dvec3(dark ? 0.55 : 0.7));
                    } else {
                        put(img, px, py, colour);
                    }
                }
        }

    // The bar: hi at the top row, lo at the bottom, in a 1-pixel black frame.
    for (int y = 0; y < plot; ++y) {
        const double db = range.hi - (y + 0.5) / plot * (range.hi - range.lo);
        fill(img, bar_x, margin + y, bar_width, 1, colour_of(db));
    }
    const glm::dvec3 black(0.0);
    fill(img, bar_x - 1, margin - 1, bar_width + 2, 1, black);
    fill(img, bar_x - 1, margin + plot, bar_width + 2, 1, black);
    fill(img, bar_x - 1, margin - 1, 1, plot + 2, black);
    fill(img, bar_x + bar_width, margin - 1, 1, plot + 2, black);
    for (const double db : ticks) {
        const int y =
            margin +
            static_cast<int>(std::lround((range.hi - db) / (range.hi - range.lo) * (plot - 1)));
        fill(img, bar_x + bar_width, y - scale / 2, tick, scale, black);
        draw_text(img, text_x, y - (7 * scale) / 2, label(db, decimals), scale, black);
    }
    return img;
}

}  // namespace fsdiff
