// Output files of the subcommands: checks of their names (a usage error,
// fsdiff::Error Kind::Usage, names the option or file and what was
// expected), before any work.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fsdiff/scene.h"

namespace fsdiff::cli {

/// `path` must end in `ext` (e.g. ".exr").
void require_extension(const std::string& option, const std::string& path, const std::string& ext);

/// For an optional output: when `path` is given (not empty), it must end in
/// `ext` and is appended to `outputs`.
void add_output(std::vector<std::string>& outputs, const std::string& option,
                const std::string& path, const std::string& ext);

/// Each output's directory must exist and be writable (fsdiff::Error, Runtime).
void check_output_paths(const std::vector<std::string>& outputs);

/// Loads the scene at `path`, prints its warnings to stderr unless `quiet`,
/// and refuses an output that is one of its input files.
std::shared_ptr<Scene> load_scene_for(const std::string& path,
                                      const std::vector<std::string>& outputs, bool quiet);

}  // namespace fsdiff::cli
