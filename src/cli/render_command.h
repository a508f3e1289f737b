// `fsdiff render`: options and the command itself.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <optional>
#include <string>

#include "fsdiff/render.h"

namespace fsdiff::cli {

/// The options CLI11 can check itself go straight into `settings` (spp,
/// depth, threads, camera, irradiance plane, --no-diffraction); the others
/// are parsed by run_render.
struct RenderOptions {
    std::string scene;
    std::string output;
    RenderSettings settings;
    std::string seed = "0";
    std::string resolution;
    std::string preview, stats;
    float exposure = 0.0f;
    bool quiet = false, progress = false;
    // Diffraction (docs/SCENE_FORMAT.md): override the scene's settings.
    std::optional<std::string> wavelength, frequency, sigma_wavelengths;
    /// The dB range of an irradiance plane's preview (10 log10(E / (1 W m^-2))).
    std::optional<std::string> db_range;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_render_command(CLI::App& app, RenderOptions& options);

/// Runs it. Returns the exit code; throws fsdiff::Error / Cancelled.
int run_render(const RenderOptions& options, const std::atomic<bool>& cancel);

}  // namespace fsdiff::cli
