#include "cli/render_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "cli/output_paths.h"
#include "cli/parse.h"
#include "cli/progress.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/preview.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"

namespace fsdiff::cli {

CLI::App* add_render_command(CLI::App& app, RenderOptions& o) {
    CLI::App* cmd = app.add_subcommand("render", "Render a glTF scene to an EXR image");
    cmd->add_option("scene", o.scene, "Scene file (.gltf or .glb)")->required();
    cmd->add_option("-o,--output", o.output, "Output image (.exr, linear radiance)")->required();
    cmd->add_option("--spp", o.settings.spp, "Samples per pixel (default: scene, else 16)")
        ->check(CLI::Range(1, kMaxSpp));
    cmd->add_option("--max-depth", o.settings.max_depth,
                    "Maximum scattering events per path (default: scene, else 8)")
        ->check(CLI::Range(0, kMaxDepth));
    cmd->add_option("--threads", o.settings.threads, "Worker threads (0 = all cores)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--seed", o.seed,
                    "Random seed; the same seed gives the same image on any --threads");
    cmd->add_option("--resolution", o.resolution,
                    "Image size WIDTHxHEIGHT (default: scene, else 640 wide)");
    cmd->add_option("--camera", o.settings.camera,
                    "Camera (or camera node) name (default: the first camera)");
    cmd->add_option("--irradiance-plane", o.settings.irradiance_plane,
                    "Render this irradiance plane (radio map) of the scene instead of a camera: "
                    "the EXR holds E in W m^-2, the preview is in dB");
    cmd->add_option(
        "--preview", o.preview,
        "Also write a PNG preview (sRGB; for an irradiance plane, dB with a colour bar)");
    cmd->add_option("--db-range", o.db_range,
                    "Irradiance-plane preview range LO,HI in dB re 1 W m^-2 "
                    "(default: the peak and 60 dB below)");
    cmd->add_option("--wavelength", o.wavelength,
                    "Diffraction wavelength in m (overrides the scene)");
    cmd->add_option("--frequency", o.frequency,
                    "Diffraction frequency in Hz, wavelength = c / f (overrides the scene)");
    cmd->add_option("--sigma-wavelengths", o.sigma_wavelengths,
                    "Beam width sigma in wavelengths (default: scene, else 25)");
    cmd->add_flag("--no-diffraction", o.settings.no_diffraction,
                  "Render as if no material had diffraction enabled");
    const std::map<std::string, Connections> connections{
        {"mis", Connections::Mis}, {"off", Connections::Off}, {"only", Connections::Only}};
    cmd->add_option("--connections", o.settings.connections,
                    "Edge connections at irradiance-plane cells and at a camera path's first "
                    "vertex (experimental): off (default), mis, or only (cells, for comparisons)")
        ->transform(CLI::CheckedTransformer(connections, CLI::ignore_case))
        ->option_text("mis|off|only");
    cmd->add_option("--connection-order", o.settings.connection_order,
                    "Highest order of the edge connections (cells, a camera's first vertex): 1 "
                    "(one edge), or 2 (also pairs of edges where no single edge connects: over a "
                    "roof, round two corners; default)")
        ->check(CLI::Range(1, 2));
    cmd->add_option("--lit-points", o.settings.camera_lobe_lit_points,
                    "Points on lit surfaces (found by rays from point and spot lights) that a "
                    "diffraction lobe the camera sees connects to, beside its own directions "
                    "(cameras only; default 4, 0: none)")
        ->check(CLI::Range(0, 64));
    const std::map<std::string, LightPaths> light_paths{
        {"all", LightPaths::All}, {"diffracted", LightPaths::Diffracted}, {"off", LightPaths::Off}};
    cmd->add_option("--light-paths", o.settings.light_paths,
                    "A camera's light paths, traced from the lights and connected to the camera "
                    "(cameras only; needs a black background): off (default), diffracted (the "
                    "paths through a diffraction: light bent into shadows, halos), or all (for "
                    "comparisons)")
        ->transform(CLI::CheckedTransformer(light_paths, CLI::ignore_case))
        ->option_text("all|diffracted|off");
    cmd->add_option("--exposure", o.exposure, "Preview exposure in stops (default 0)");
    cmd->add_option("--stats", o.stats, "Write timings and ray counts as JSON");
    cmd->add_flag("--progress", o.progress,
                  "Show the progress bar even when stderr is not a terminal");
    cmd->add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
    return cmd;
}

int run_render(const RenderOptions& o, const std::atomic<bool>& cancel) {
    using clock = std::chrono::steady_clock;
    require_extension("--output", o.output, ".exr");
    std::vector<std::string> outputs = {o.output};
    add_output(outputs, "--preview", o.preview, ".png");
    add_output(outputs, "--stats", o.stats, ".json");
    RenderSettings settings = o.settings;
    settings.diffraction.wavelength_m = parse_wave(o.wavelength, o.frequency, false);
    if (o.sigma_wavelengths)
        settings.diffraction.sigma_wavelengths =
            parse_positive_number("--sigma-wavelengths", *o.sigma_wavelengths, "wavelengths");
    std::optional<DbRange> db_range;
    if (o.db_range) {
        if (settings.irradiance_plane.empty())
            throw Error(Error::Kind::Usage,
                        "--db-range: only for the preview of an --irradiance-plane");
        db_range = parse_db_range("--db-range", *o.db_range);
    }
    if (!settings.irradiance_plane.empty() && !settings.camera.empty())
        throw Error(Error::Kind::Usage, "--camera and --irradiance-plane: give one of them");
    settings.seed = parse_seed("--seed", o.seed);
    if (!o.resolution.empty()) {
        const auto [w, h] = parse_resolution("--resolution", o.resolution);
        settings.width = w;
        settings.height = h;
    }
    // Fail before the (possibly long) render, not after it.
    check_output_paths(outputs);

    RenderStats stats;
    auto t0 = clock::now();
    const std::shared_ptr<Scene> scene = load_scene_for(o.scene, outputs, o.quiet);
    stats.load_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    stats.build_seconds = scene->summary().build_seconds;

    const bool show_progress = !o.quiet && (o.progress || isatty(STDERR_FILENO));
    ProgressBar bar;
    RenderControl control;
    control.cancel = &cancel;
    if (show_progress)
        control.progress = [&](std::uint64_t done, std::uint64_t total) {
            bar.update(done, total);
        };
    Image image = render(*scene, settings, &stats, &control);
    bar.finish();
    if (!o.quiet && stats.invalid_samples > 0)
        std::fprintf(stderr, "warning: %llu path samples were NaN or infinite and counted as 0\n",
                     static_cast<unsigned long long>(stats.invalid_samples));

    // All outputs appear together, or none: staged, then renamed. A Ctrl-C
    // that arrives after the render but before the renames still cancels.
    t0 = clock::now();
    image.metadata.emplace_back("fsdiff:scene", o.scene);
    StagedOutputs staged;
    staged.add(o.output, [&](const std::string& tmp) { write_exr_file(image, o.output, tmp); });
    if (!o.preview.empty()) {
        if (settings.irradiance_plane.empty()) {
            staged.add(o.preview, [&](const std::string& tmp) {
                write_png_file(image, o.exposure, o.preview, tmp);
            });
        } else {
            const Image preview =
                db_preview(image, 0.0, db_range ? *db_range : default_db_range(image));
            staged.add(o.preview, [&, preview](const std::string& tmp) {
                write_png_file(preview, 0.0f, o.preview, tmp);
            });
        }
    }
    stats.write_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    if (!o.stats.empty()) {
        const std::string text = render_stats_json(stats, o.scene);
        staged.add(o.stats, [&](const std::string& tmp) { write_text_file(text, o.stats, tmp); });
    }
    if (cancel.load())
        throw Cancelled();
    staged.commit();
    if (!o.quiet)
        std::fprintf(
            stderr, "wrote %s (%dx%d, %d spp, %.2f s, %.2f Msamples/s)\n", o.output.c_str(),
            stats.width, stats.height, stats.spp, stats.render_seconds,
            static_cast<double>(stats.samples) / std::max(stats.render_seconds, 1e-9) * 1e-6);
    return 0;
}

}  // namespace fsdiff::cli
