// `fsdiff render`: options and the command itself.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <optional>
#include <string>

namespace fsdiff::cli {

struct RenderOptions {
    std::string scene;
    std::string output;
    std::optional<int> spp, max_depth;
    int threads = 0;
    std::string seed = "0";
    std::string resolution;
    std::string camera;
    std::string preview, stats;
    float exposure = 0.0f;
    bool quiet = false, progress = false;
    // Diffraction (docs/SCENE_FORMAT.md): override the scene's settings.
    std::optional<std::string> wavelength, frequency, sigma_wavelengths;
    bool no_diffraction = false;
    // Irradiance planes: render this one instead of a camera; --preview
    // then shows 10 log10(E / (1 W m^-2)) over --db-range.
    std::string irradiance_plane;
    std::optional<std::string> db_range;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_render_command(CLI::App& app, RenderOptions& options);

/// Runs it. Returns the exit code; throws fsdiff::Error / Cancelled.
int run_render(const RenderOptions& options, const std::atomic<bool>& cancel);

}  // namespace fsdiff::cli
