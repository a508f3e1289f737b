#include "cli/render_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/colormap.h"
#include "cli/output_paths.h"
#include "cli/parse.h"
#include "cli/progress.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "fsdiff/version.h"
#include "io/atomic_file.h"

namespace fsdiff::cli {

namespace fs = std::filesystem;

CLI::App* add_render_command(CLI::App& app, RenderOptions& o) {
    CLI::App* cmd = app.add_subcommand("render", "Render a glTF scene to an EXR image");
    cmd->add_option("scene", o.scene, "Scene file (.gltf or .glb)")->required();
    cmd->add_option("-o,--output", o.output, "Output image (.exr, linear radiance)")->required();
    cmd->add_option("--spp", o.spp, "Samples per pixel (default: scene, else 16)")
        ->check(CLI::Range(1, kMaxSpp));
    cmd->add_option("--max-depth", o.max_depth,
                    "Maximum scattering events per path (default: scene, else 8)")
        ->check(CLI::Range(0, kMaxDepth));
    cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--seed", o.seed,
                    "Random seed; the same seed gives the same image on any --threads");
    cmd->add_option("--resolution", o.resolution,
                    "Image size WIDTHxHEIGHT (default: scene, else 640 wide)");
    cmd->add_option("--camera", o.camera,
                    "Camera (or camera node) name (default: the first camera)");
    cmd->add_option("--irradiance-plane", o.irradiance_plane,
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
    cmd->add_flag("--no-diffraction", o.no_diffraction,
                  "Render as if no material had diffraction enabled");
    cmd->add_option("--exposure", o.exposure, "Preview exposure in stops (default 0)");
    cmd->add_option("--stats", o.stats, "Write timings and ray counts as JSON");
    cmd->add_flag("--progress", o.progress,
                  "Show the progress bar even when stderr is not a terminal");
    cmd->add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
    return cmd;
}

namespace {

std::string stats_json(const RenderStats& s, const RenderOptions& o) {
    nlohmann::ordered_json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = o.scene;
    j["width"] = s.width;
    j["height"] = s.height;
    j["spp"] = s.spp;
    j["max_depth"] = s.max_depth;
    j["threads"] = s.threads;
    j["seconds"] = {{"load", s.load_seconds},
                    {"build", s.build_seconds},
                    {"render", s.render_seconds},
                    {"write", s.write_seconds}};
    j["rays"] = {{"camera", s.camera_rays},
                 {"bounce", s.bounce_rays},
                 {"shadow", s.shadow_rays},
                 {"total", s.rays()}};
    j["samples"] = s.samples;
    j["diffraction"] = s.diffraction;
    if (s.diffraction) {
        const DiffractionStats& d = s.diffraction_stats;
        const double lobes = d.lobes > 0 ? static_cast<double>(d.lobes) : 1.0;
        j["wavelength_m"] = s.wavelength_m;
        j["lobes"] = {{"footprint_queries", d.footprint_queries},
                      {"footprint_skips", d.footprint_skips},
                      {"built", d.lobes},
                      {"mean_edges", static_cast<double>(d.lobe_edges) / lobes},
                      {"mean_quality", d.quality_sum / lobes},
                      {"diffracted_paths", d.diffracted},
                      {"no_exit_point", d.no_exit_point}};
        j["lobe_seconds"] = {{"footprint_query", d.query_seconds},
                             {"construction", d.build_seconds},
                             {"eval_and_sample", d.eval_seconds}};
    }
    j["invalid_samples"] = s.invalid_samples;
    const double t = s.render_seconds > 0 ? s.render_seconds : 1e-9;
    j["samples_per_second"] = static_cast<double>(s.samples) / t;
    j["rays_per_second"] = static_cast<double>(s.rays()) / t;
    return j.dump(2) + "\n";
}

}  // namespace

int run_render(const RenderOptions& o, const std::atomic<bool>& cancel) {
    using clock = std::chrono::steady_clock;
    require_extension("--output", o.output, ".exr");
    if (!o.preview.empty())
        require_extension("--preview", o.preview, ".png");
    if (!o.stats.empty())
        require_extension("--stats", o.stats, ".json");
    RenderSettings settings;
    if (o.wavelength && o.frequency)
        throw Error(Error::Kind::Usage, "--wavelength and --frequency: give one of them");
    if (o.wavelength)
        settings.diffraction.wavelength_m =
            parse_positive_number("--wavelength", *o.wavelength, "m");
    if (o.frequency) {
        const double f = parse_positive_number("--frequency", *o.frequency, "Hz");
        if (!(f >= kMinFrequency_hz))
            usage_error("--frequency",
                        "a frequency of at least 299.792458 Hz (wavelength <= 1e6 m)",
                        *o.frequency);
        settings.diffraction.wavelength_m = wavelength_of_frequency(f);
    }
    if (o.sigma_wavelengths)
        settings.diffraction.sigma_wavelengths =
            parse_positive_number("--sigma-wavelengths", *o.sigma_wavelengths, "wavelengths");
    settings.no_diffraction = o.no_diffraction;
    settings.irradiance_plane = o.irradiance_plane;
    std::optional<DbRange> db_range;
    if (o.db_range) {
        if (o.irradiance_plane.empty())
            throw Error(Error::Kind::Usage,
                        "--db-range: only for the preview of an --irradiance-plane");
        db_range = parse_db_range("--db-range", *o.db_range);
    }
    if (!o.irradiance_plane.empty() && !o.camera.empty())
        throw Error(Error::Kind::Usage, "--camera and --irradiance-plane: give one of them");
    settings.spp = o.spp;
    settings.max_depth = o.max_depth;
    settings.threads = o.threads;
    settings.seed = parse_seed("--seed", o.seed);
    settings.camera = o.camera;
    if (!o.resolution.empty()) {
        const auto [w, h] = parse_resolution("--resolution", o.resolution);
        settings.width = w;
        settings.height = h;
    }
    std::vector<std::string> outputs = {o.output};
    if (!o.preview.empty())
        outputs.push_back(o.preview);
    if (!o.stats.empty())
        outputs.push_back(o.stats);
    // Fail before the (possibly long) render, not after it.
    for (const auto& out : outputs)
        check_output_path(out);

    RenderStats stats;
    auto t0 = clock::now();
    const std::shared_ptr<Scene> scene = load_scene(o.scene);
    stats.load_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    stats.build_seconds = scene->summary().build_seconds;
    if (!o.quiet)
        for (const auto& w : scene->summary().warnings)
            std::fprintf(stderr, "warning: %s\n", w.c_str());
    check_outputs_distinct(outputs, scene->input_files());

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
        if (o.irradiance_plane.empty()) {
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
        const std::string text = stats_json(stats, o);
        staged.add(o.stats, [&](const std::string& tmp) {
            std::ofstream f(tmp);
            f << text;
            if (!f.flush())
                throw Error(Error::Kind::Runtime, o.stats + ": cannot write");
        });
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
