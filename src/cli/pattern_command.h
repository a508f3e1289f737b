// `fsdiff pattern`: the free-space diffraction lobe of one beam through a
// scene, written as an image of g_xi over direction cosines (README.md).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <optional>
#include <string>

namespace fsdiff::cli {

/// Option values as typed: every number is parsed and checked by
/// run_pattern, so that each error names its option and what was expected.
struct PatternOptions {
    std::string scene;
    std::string point, dir;                            ///< "X,Y,Z" (m, world) and "DX,DY,DZ"
    std::optional<std::string> wavelength, frequency;  ///< m, Hz: exactly one
    std::string sigma_wavelengths = "25";
    std::optional<std::string> extent;  ///< default min(1, 5 / sigma_wavelengths)
    std::string res = "256";
    std::string output, preview, json;
    std::optional<std::string> db_range;  ///< "LO,HI" in dB
    std::string samples = "0", samples_csv, seed = "0";
    bool quiet = false;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_pattern_command(CLI::App& app, PatternOptions& options);

/// Runs it. Returns the exit code; throws fsdiff::Error / Cancelled.
int run_pattern(const PatternOptions& options, const std::atomic<bool>& cancel);

}  // namespace fsdiff::cli
