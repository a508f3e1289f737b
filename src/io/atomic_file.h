// Write-to-temporary-then-rename, so that a reader never sees a partial
// file under the final name and an interrupted write leaves nothing behind
// but (at worst) a hidden temporary that the next write replaces.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fsdiff/image.h"

namespace fsdiff {

using FileWriter = std::function<void(const std::string& file)>;

/// Calls write(tmp_path) with a temporary path in the directory of `path`
/// that keeps its extension, then renames it to `path`. On any exception the
/// temporary is removed and the exception propagates.
void write_atomically(const std::string& path, const FileWriter& write);

/// The temporary name used for `path`: ".NAME.partial-PID.EXT" beside it.
std::string temporary_path_for(const std::string& path);

/// Several outputs that appear together or not at all: each is written to its
/// temporary when added; commit() renames them all. Temporaries not committed
/// (an exception, a cancelled run) are removed by the destructor.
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

/// Writers of one file each, without the temporary-and-rename step; the
/// image format is chosen from `format_name`'s extension.
void write_exr_file(const Image& image, const std::string& format_name, const std::string& file);
void write_png_file(const Image& image, float exposure_stops, const std::string& format_name,
                    const std::string& file);

}  // namespace fsdiff
