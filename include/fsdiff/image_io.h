// Writing images. Every writer writes to a temporary file in the target
// directory and renames it into place, so an interrupted or failed write
// never leaves a truncated file under the requested name.
#pragma once

#include <string>

#include "fsdiff/image.h"

namespace fsdiff {

/// Writes a float EXR with the image's channels and metadata.
/// Throws fsdiff::Error (Runtime) when the file cannot be written.
void write_exr(const Image& image, const std::string& path);

/// Writes an 8-bit sRGB PNG preview of an RGB radiance image: each value is
/// multiplied by 2^exposure_stops, clamped to [0, 1] and sRGB-encoded.
void write_png_preview(const Image& image, const std::string& path, float exposure_stops = 0.0f);

/// Reads a float image (EXR or anything OpenImageIO reads). Used by tests
/// and tools; throws fsdiff::Error (Input) on failure.
Image read_image(const std::string& path);

/// Checks that `path` can be created: its directory exists and is writable.
/// Throws fsdiff::Error (Runtime) naming the path otherwise.
void check_output_path(const std::string& path);

}  // namespace fsdiff
