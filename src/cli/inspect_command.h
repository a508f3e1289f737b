// `fsdiff inspect`: the report of fsdiff/inspect.h on stdout, optionally
// also as JSON (README.md, "fsdiff inspect").
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace fsdiff::cli {

struct InspectOptions {
    std::string scene;
    std::string json;  ///< also write the report as JSON here (empty: no)
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_inspect_command(CLI::App& app, InspectOptions& options);

/// Prints the report to stdout (warnings to stderr). Returns the exit code;
/// throws fsdiff::Error (a missing or malformed scene, a bad --json name).
int run_inspect(const InspectOptions& options);

}  // namespace fsdiff::cli
