// Writing outputs (images, text). Every writer writes to a temporary file in
// the target directory and renames it into place, so an interrupted or
// failed write never leaves a truncated file under the requested name, and
// no output overwrites an input (check_outputs_distinct).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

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

/// No output may overwrite an input or another output (compared as
/// canonical absolute paths, so "a/../b.exr" and "b.exr" are the same
/// file). Throws fsdiff::Error (Usage) naming the output.
void check_outputs_distinct(const std::vector<std::string>& outputs,
                            const std::vector<std::string>& inputs);

/// Writes one file at the path it is given (a temporary, for StagedOutputs).
using FileWriter = std::function<void(const std::string& file)>;

/// Several outputs that appear together or not at all: each is written to
/// its temporary (".NAME.partial-PID.EXT" beside it) when added; commit()
/// renames them all. Temporaries not committed (an exception, a cancelled
/// run) are removed by the destructor.
class StagedOutputs {
  public:
    StagedOutputs() = default;
    StagedOutputs(const StagedOutputs&) = delete;
    StagedOutputs& operator=(const StagedOutputs&) = delete;
    ~StagedOutputs();
    void add(const std::string& path, const FileWriter& write);
    void commit();

  private:
    std::vector<std::pair<std::string, std::string>> staged_;  // (temporary, final)
};

/// Writers of one file each, without the temporary-and-rename step (for
/// StagedOutputs): the image format is chosen from `format_name`'s
/// extension, which also names the file in errors (fsdiff::Error, Runtime).
void write_exr_file(const Image& image, const std::string& format_name, const std::string& file);
/// As write_png_preview.
void write_png_file(const Image& image, float exposure_stops, const std::string& format_name,
                    const std::string& file);
/// `text` as it is (a JSON report, for instance).
void write_text_file(const std::string& text, const std::string& format_name,
                     const std::string& file);

}  // namespace fsdiff
