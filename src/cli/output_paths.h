// Checks of output file names shared by the subcommands: a usage error
// (fsdiff::Error, Kind::Usage) names the option or file and what was expected.
#pragma once

#include <string>
#include <vector>

namespace fsdiff::cli {

/// `path` must end in `ext` (e.g. ".exr").
void require_extension(const std::string& option, const std::string& path, const std::string& ext);

/// No output may overwrite an input or another output (compared as
/// canonical absolute paths, so "a/../b.exr" and "b.exr" are the same file).
void check_outputs_distinct(const std::vector<std::string>& outputs,
                            const std::vector<std::string>& inputs);

}  // namespace fsdiff::cli
