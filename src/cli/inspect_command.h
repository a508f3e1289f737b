// `fsdiff inspect`: what a scene holds (geometry, edges, materials, lights,
// sensors) and which effects a render of it will simulate, and why
// (ALGORITHM.md section 7). For diffraction it compares the lobe's angular
// width, about 0.65 lambda / e (S2.28) for the scene's typical silhouette
// edge length e, with the angular resolution of each sensor (README.md,
// "fsdiff inspect").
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
