// Runs the fsdiff executable for end-to-end tests.
#pragma once

#include <string>
#include <vector>

namespace fsdiff::test {

struct CliResult {
    int exit_code = -1;  ///< the process's exit status; 128 + N if killed by signal N
    std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `fsdiff ARGS...` (no shell: arguments are passed as they are).
CliResult run_cli(const std::vector<std::string>& args);

/// Starts `fsdiff ARGS...`, sends SIGINT as soon as its output contains
/// `marker` (an event that says the run is under way, e.g. the progress
/// bar's "%"), and waits for it to end. No clock is involved: on a loaded
/// machine the signal still arrives after the marker, never before the
/// program could handle it. If the output ends without the marker, no
/// signal is sent.
CliResult run_cli_interrupted(const std::vector<std::string>& args, const std::string& marker);

/// A fresh empty directory under the build's temporary area.
std::string temp_dir(const std::string& name);

/// Absolute path of a file in the source tree.
std::string source_path(const std::string& relative);

}  // namespace fsdiff::test
