#include "cli/pattern_command.h"

#include <cstdio>

#include "cli/output_paths.h"
#include "cli/parse.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/pattern.h"
#include "fsdiff/preview.h"
#include "fsdiff/scene.h"
#include "fsdiff/units.h"

namespace fsdiff::cli {

namespace {

constexpr std::uint64_t kMaxSamples = 100000000;  // 1e8 rows is ~6 GB of CSV
constexpr int kMaxRes = 8192;

std::string format_number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// Everything the command needs, parsed and checked; `info` holds the grid
// and the samples.
struct Request {
    PatternBeam beam;
    PatternJsonInfo info;
    std::optional<DbRange> db_range;
    std::vector<std::string> outputs;
};

Request parse_request(const PatternOptions& o) {
    Request r;
    r.beam.point_m = parse_vec3("--point", o.point);
    const std::optional<std::array<double, 3>> d = unit_direction(parse_vec3("--dir", o.dir));
    if (!d)
        usage_error("--dir", "a direction of finite, non-zero length", o.dir);
    r.beam.direction = *d;
    r.beam.wavelength_m = *parse_wave(o.wavelength, o.frequency, true);
    const double sigma_wavelengths =
        parse_positive_number("--sigma-wavelengths", o.sigma_wavelengths, "wavelengths");
    r.beam.sigma_m = sigma_wavelengths * r.beam.wavelength_m;
    if (!beam_is_representable(r.beam.wavelength_m, r.beam.sigma_m))
        usage_error("--sigma-wavelengths",
                    "a beam width sigma = S x wavelength that is finite and > 0 (sigma = " +
                        format_number(r.beam.sigma_m) + " m)",
                    o.sigma_wavelengths);
    if (o.extent) {
        double e = 0;
        if (!parse_finite(*o.extent, e) || !(e > 0.0) || e > 1.0)
            usage_error("--extent", "a number in (0, 1]", *o.extent);
        r.info.extent = e;
    } else {
        r.info.extent = default_pattern_extent(sigma_wavelengths);
    }
    r.info.res = static_cast<int>(parse_count("--res", o.res, 1, kMaxRes));
    r.info.samples = parse_count("--samples", o.samples, 0, kMaxSamples);
    r.info.seed = parse_seed("--seed", o.seed);
    if (r.info.samples > 0 && o.samples_csv.empty())
        throw Error(Error::Kind::Usage,
                    "--samples " + o.samples + ": needs --samples-csv FILE.csv to write them to");
    if (r.info.samples == 0 && !o.samples_csv.empty())
        throw Error(Error::Kind::Usage,
                    "--samples-csv: needs --samples N with N > 0 (no samples to write)");
    if (o.db_range)
        r.db_range = parse_db_range("--db-range", *o.db_range);

    require_extension("--output", o.output, ".exr");
    r.outputs.push_back(o.output);
    add_output(r.outputs, "--preview", o.preview, ".png");
    add_output(r.outputs, "--json", o.json, ".json");
    add_output(r.outputs, "--samples-csv", o.samples_csv, ".csv");
    check_outputs_distinct(r.outputs, {});
    return r;
}

}  // namespace

CLI::App* add_pattern_command(CLI::App& app, PatternOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "pattern",
        "Write the free-space diffraction lobe of one beam through a scene: g_xi = "
        "|psi_hat(xi)|^2 / P_A per unit xi-area over the direction cosines xi of the lobe "
        "frame (t, b, d)");
    const auto option = [&](const char* name, auto& value, const std::string& help,
                            const char* type) {
        return cmd->add_option(name, value, help)->type_name(type);
    };
    option("scene", o.scene, "Scene file (.gltf or .glb)", "FILE")->required();
    option("--point", o.point, "Beam point, world coordinates, m", "X,Y,Z")->required();
    option("--dir", o.dir, "Beam direction of travel, world (normalised)", "DX,DY,DZ")->required();
    option("--wavelength", o.wavelength, "Wavelength, m (exactly one of this and --frequency)",
           "METRES");
    option(
        "--frequency", o.frequency,
        "Frequency (wavelength = " + std::to_string(static_cast<long>(kSpeedOfLight)) + " m/s / f)",
        "HZ");
    option("--sigma-wavelengths", o.sigma_wavelengths,
           "Beam width sigma (std. dev. of the intensity) in wavelengths (default 25); the "
           "footprint radius is 3 sigma",
           "S");
    option("--extent", o.extent,
           "Grid half-width: xi in [-E, E]^2, E in (0, 1] (default min(1, 5 / S): 0.2 at S = 25)",
           "E");
    option("--res", o.res, "Grid size: N x N pixels, N in [1, 8192] (default 256)", "N");
    option("-o,--output", o.output,
           "The lobe (.exr, one float channel Y = g_xi; pixel (i, j) at xi = (-E + (i + 1/2) 2E/N, "
           "E - (j + 1/2) 2E/N))",
           "FILE.exr")
        ->required();
    option("--preview", o.preview,
           "Also write 10 log10 g_xi as a PNG with a colour bar in dB (cubehelix; |xi| >= 1 "
           "checkered grey)",
           "FILE.png");
    option("--db-range", o.db_range,
           "Preview range in dB of g_xi (default: peak pixel - 60 dB to the peak)", "LO,HI");
    option("--json", o.json,
           "Write the frame, wavelength, sigma, powers (P_A, P0_hat, D, Q), the integral of g_xi "
           "over the disk and the edge pieces as JSON",
           "FILE.json");
    option("--samples", o.samples,
           "Draw N samples from the lobe's sampler, N in [0, 1e8] (default 0)", "N");
    option("--samples-csv", o.samples_csv,
           "Where the samples go (header xi_x,xi_y,weight; weight = eval / pdf)", "FILE.csv");
    option("--seed", o.seed, "Seed of the samples (default 0)", "K");
    cmd->add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
    return cmd;
}

int run_pattern(const PatternOptions& o, const std::atomic<bool>& cancel) {
    Request r = parse_request(o);
    PatternJsonInfo& info = r.info;
    // Fail before the work, not after it.
    check_output_paths(r.outputs);
    const std::shared_ptr<Scene> scene = load_scene_for(o.scene, r.outputs, o.quiet);

    const Pattern pattern(*scene, r.beam);
    const std::array<double, 3>& p = r.beam.point_m;
    if (pattern.empty() && !o.quiet)
        std::fprintf(stderr,
                     "warning: no silhouette edge of the scene lies in the footprint (radius %g m "
                     "around %.17g,%.17g,%.17g; %zu triangles within it): the lobe is zero, D = "
                     "0\n",
                     pattern.footprint_radius_m(), p[0], p[1], p[2], pattern.footprint_triangles());

    const Image image = pattern.image(info.extent, info.res, o.scene);
    if (cancel.load())
        throw Cancelled();
    info.scene = o.scene;
    info.peak_g = peak_value(image);
    const DbRange range = r.db_range ? *r.db_range : default_db_range(image);
    if (!o.preview.empty())
        info.preview_db_range = range;
    if (!o.json.empty())
        info.integral = pattern.integrate_over_disk();
    if (cancel.load())
        throw Cancelled();

    // All outputs appear together, or none: staged, then renamed.
    StagedOutputs staged;
    staged.add(o.output, [&](const std::string& tmp) { write_exr_file(image, o.output, tmp); });
    if (!o.preview.empty()) {
        const Image preview = db_preview(image, info.extent, range);
        staged.add(o.preview,
                   [&](const std::string& tmp) { write_png_file(preview, 0.0f, o.preview, tmp); });
    }
    if (!o.json.empty()) {
        const std::string text = pattern.json(info);
        staged.add(o.json, [&](const std::string& tmp) { write_text_file(text, o.json, tmp); });
    }
    if (info.samples > 0)
        staged.add(o.samples_csv, [&](const std::string& tmp) {
            write_samples_csv(pattern, info.samples, info.seed, o.samples_csv, tmp, &cancel);
        });
    if (cancel.load())
        throw Cancelled();
    staged.commit();
    if (!o.quiet)
        std::fprintf(stderr,
                     "wrote %s (%dx%d, xi in [-%g, %g]^2, %zu edge pieces, P_A = %.4g, D = %.4g, "
                     "peak %.4g)\n",
                     o.output.c_str(), info.res, info.res, info.extent, info.extent,
                     pattern.edges().size(), pattern.intercepted_power(),
                     pattern.diffracted_ratio(), info.peak_g);
    return 0;
}

}  // namespace fsdiff::cli
