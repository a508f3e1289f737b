// Write-to-temporary-then-rename, so that a reader never sees a partial
// file under the final name and an interrupted write leaves nothing behind
// but (at worst) a hidden temporary that the next write replaces.
#pragma once

#include <string>

#include "fsdiff/image_io.h"  // FileWriter; StagedOutputs and the one-file writers are public

namespace fsdiff {

/// Calls write(tmp_path) with a temporary path in the directory of `path`
/// that keeps its extension, then renames it to `path`. On any exception the
/// temporary is removed and the exception propagates.
void write_atomically(const std::string& path, const FileWriter& write);

/// The temporary name used for `path`: ".NAME.partial-PID.EXT" beside it.
std::string temporary_path_for(const std::string& path);

}  // namespace fsdiff
