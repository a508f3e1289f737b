#include "cli/pattern_command.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cli/colormap.h"
#include "cli/footprint_gather.h"
#include "cli/lobe_report.h"
#include "cli/output_paths.h"
#include "cli/parse.h"
#include "core/rng.h"
#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "fsdiff/scene.h"
#include "fsdiff/version.h"
#include "geometry/footprint_query.h"
#include "io/atomic_file.h"
#include "render/scene_data.h"

namespace fsdiff::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMaxSamples = 100000000;  // 1e8 rows is ~6 GB of CSV
constexpr int kMaxRes = 8192;

glm::dvec3 parse_vec3(const std::string& option, const std::string& text) {
    const std::vector<double> v = parse_list(option, text, 3, "three finite numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t lo,
                          std::uint64_t hi) {
    const std::string expected =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (text.empty() || text.size() > 19 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        usage_error(option, expected, text);
    const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
    if (v < lo || v > hi)
        usage_error(option, expected, text);
    return v;
}

std::string format_vec(const glm::dvec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
    return buf;
}

std::string format_number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// Everything the command needs, parsed and checked.
struct Request {
    glm::dvec3 point{0.0}, dir{0.0};
    double wavelength = 0, sigma = 0, extent = 0;
    int res = 0;
    std::uint64_t samples = 0, seed = 0;
    std::optional<DbRange> db_range;
    std::vector<std::string> outputs;
};

Request parse_request(const PatternOptions& o) {
    Request r;
    r.point = parse_vec3("--point", o.point);
    r.dir = parse_vec3("--dir", o.dir);
    const double len = glm::length(r.dir);
    if (!(len > 0.0) || !std::isfinite(len))
        usage_error("--dir", "a direction of finite, non-zero length", o.dir);
    r.dir /= len;

    if (o.wavelength.has_value() == o.frequency.has_value())
        throw Error(Error::Kind::Usage,
                    std::string("--wavelength, --frequency: give exactly one of them (got ") +
                        (o.wavelength ? "both" : "neither") + ")");
    if (o.wavelength) {
        r.wavelength = parse_positive_number("--wavelength", *o.wavelength, "m");
    } else {
        r.wavelength =
            wavelength_of_frequency(parse_positive_number("--frequency", *o.frequency, "Hz"));
        if (!std::isfinite(r.wavelength))
            usage_error("--frequency", "a frequency whose wavelength c/f is finite", *o.frequency);
    }
    const double s =
        parse_positive_number("--sigma-wavelengths", o.sigma_wavelengths, "wavelengths");
    r.sigma = s * r.wavelength;
    // sigma, the footprint radius (3 sigma) and k = 2 pi / lambda must all be
    // representable for the aperture's arithmetic.
    if (!std::isfinite(r.sigma * 4.0) || !(r.sigma > 0.0) ||
        !std::isfinite(6.283185307179586 / r.wavelength))
        usage_error("--sigma-wavelengths",
                    "a beam width sigma = S x wavelength that is finite and > 0 (sigma = " +
                        format_number(r.sigma) + " m)",
                    o.sigma_wavelengths);

    if (o.extent) {
        double e = 0;
        if (!parse_finite(*o.extent, e) || !(e > 0.0) || e > 1.0)
            usage_error("--extent", "a number in (0, 1]", *o.extent);
        r.extent = e;
    } else {
        r.extent = std::min(1.0, 5.0 / s);
    }
    r.res = static_cast<int>(parse_count("--res", o.res, 1, kMaxRes));
    r.samples = parse_count("--samples", o.samples, 0, kMaxSamples);
    r.seed = parse_seed("--seed", o.seed);
    if (r.samples > 0 && o.samples_csv.empty())
        throw Error(Error::Kind::Usage,
                    "--samples " + o.samples + ": needs --samples-csv FILE.csv to write them to");
    if (r.samples == 0 && !o.samples_csv.empty())
        throw Error(Error::Kind::Usage,
                    "--samples-csv: needs --samples N with N > 0 (no samples to write)");
    if (o.db_range) {
        r.db_range = parse_db_range("--db-range", *o.db_range);
    }

    require_extension("--output", o.output, ".exr");
    r.outputs.push_back(o.output);
    if (!o.preview.empty()) {
        require_extension("--preview", o.preview, ".png");
        r.outputs.push_back(o.preview);
    }
    if (!o.json.empty()) {
        require_extension("--json", o.json, ".json");
        r.outputs.push_back(o.json);
    }
    if (!o.samples_csv.empty()) {
        require_extension("--samples-csv", o.samples_csv, ".csv");
        r.outputs.push_back(o.samples_csv);
    }
    check_outputs_distinct(r.outputs, {});
    return r;
}

// One row per sample, "xi_x,xi_y,weight" (weight = eval / pdf), from one
// PCG32 stream of the seed: the same seed gives the same file.
void write_samples(const diffraction::Lobe& lobe, std::uint64_t count, std::uint64_t seed,
                   const std::string& format_name, const std::string& file,
                   const std::atomic<bool>& cancel) {
    std::FILE* f = std::fopen(file.c_str(), "w");
    if (!f)
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
    Rng rng(seed, 0x5a4d9e1f0b3c2a17ull);  // a stream of its own, distinct from any render's
    bool ok = std::fputs("xi_x,xi_y,weight\n", f) >= 0;
    for (std::uint64_t i = 0; i < count && ok; ++i) {
        if (i % 65536 == 0 && cancel.load()) {
            std::fclose(f);
            throw Cancelled();  // the staged temporary is removed
        }
        const double u_select = rng.uniform_double();
        const double u0 = rng.uniform_double(), u1 = rng.uniform_double();
        const diffraction::LobeSample s = lobe.sample(u_select, {u0, u1});
        ok = std::fprintf(f, "%.17g,%.17g,%.17g\n", s.xi.x, s.xi.y, s.weight) > 0;
    }
    ok = std::fclose(f) == 0 && ok;
    if (!ok)
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
}

void write_text(const std::string& text, const std::string& format_name, const std::string& file) {
    std::ofstream f(file);
    f << text;
    if (!f.flush())
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
}

}  // namespace

CLI::App* add_pattern_command(CLI::App& app, PatternOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "pattern",
        "Write the free-space diffraction lobe of one beam through a scene: g_xi = "
        "|psi_hat(xi)|^2 / P_A per unit xi-area over the direction cosines xi of the lobe "
        "frame (t, b, d)");
    cmd->add_option("scene", o.scene, "Scene file (.gltf or .glb)")->required()->type_name("FILE");
    cmd->add_option("--point", o.point, "Beam point, world coordinates, m")
        ->required()
        ->type_name("X,Y,Z");
    cmd->add_option("--dir", o.dir, "Beam direction of travel, world (normalised)")
        ->required()
        ->type_name("DX,DY,DZ");
    cmd->add_option("--wavelength", o.wavelength,
                    "Wavelength, m (exactly one of this and --frequency)")
        ->type_name("METRES");
    cmd->add_option("--frequency", o.frequency, "Frequency (wavelength = 299792458 m/s / f)")
        ->type_name("HZ");
    cmd->add_option("--sigma-wavelengths", o.sigma_wavelengths,
                    "Beam width sigma (std. dev. of the intensity) in wavelengths (default 25); "
                    "the footprint radius is 3 sigma")
        ->type_name("S");
    cmd->add_option("--extent", o.extent,
                    "Grid half-width: xi in [-E, E]^2, E in (0, 1] (default min(1, 5 / S): 0.2 "
                    "at S = 25)")
        ->type_name("E");
    cmd->add_option("--res", o.res, "Grid size: N x N pixels, N in [1, 8192] (default 256)")
        ->type_name("N");
    cmd->add_option("-o,--output", o.output,
                    "The lobe (.exr, one float channel Y = g_xi; pixel (i, j) at xi = "
                    "(-E + (i + 1/2) 2E/N, E - (j + 1/2) 2E/N))")
        ->required()
        ->type_name("FILE.exr");
    cmd->add_option("--preview", o.preview,
                    "Also write 10 log10 g_xi as a PNG with a colour bar in dB (cubehelix; "
                    "|xi| >= 1 checkered grey)")
        ->type_name("FILE.png");
    cmd->add_option("--db-range", o.db_range,
                    "Preview range in dB of g_xi (default: peak pixel - 60 dB to the peak)")
        ->type_name("LO,HI");
    cmd->add_option("--json", o.json,
                    "Write the frame, wavelength, sigma, powers (P_A, P0_hat, D, Q), the integral "
                    "of g_xi over the disk and the edge pieces as JSON")
        ->type_name("FILE.json");
    cmd->add_option("--samples", o.samples,
                    "Draw N samples from the lobe's sampler, N in [0, 1e8] (default 0)")
        ->type_name("N");
    cmd->add_option("--samples-csv", o.samples_csv,
                    "Where the samples go (header xi_x,xi_y,weight; weight = eval / pdf)")
        ->type_name("FILE.csv");
    cmd->add_option("--seed", o.seed, "Seed of the samples (default 0)")->type_name("K");
    cmd->add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
    return cmd;
}

int run_pattern(const PatternOptions& o, const std::atomic<bool>& cancel) {
    const Request r = parse_request(o);
    // Fail before the work, not after it.
    for (const auto& out : r.outputs)
        check_output_path(out);

    const std::shared_ptr<Scene> scene = load_scene(o.scene);
    if (!o.quiet)
        for (const auto& w : scene->summary().warnings)
            std::fprintf(stderr, "warning: %s\n", w.c_str());
    check_outputs_distinct(r.outputs, scene->input_files());

    const diffraction::ApertureSettings settings;
    diffraction::Beam beam;
    beam.p = r.point;
    beam.d = r.dir;
    beam.wavelength_m = r.wavelength;
    beam.sigma_m = r.sigma;
    const double radius = settings.footprint_sigmas * r.sigma;
    const Footprint footprint = gather_footprint(scene->data().meshes, r.point, r.dir, radius,
                                                 kFootprintDepthRadii * radius);
    const diffraction::Lobe lobe(diffraction::build_aperture(footprint.triangles, beam, settings));
    if (lobe.empty() && !o.quiet)
        std::fprintf(stderr,
                     "warning: no silhouette edge of the scene lies in the footprint (radius %g m "
                     "around %s; %zu triangles within it): the lobe is zero, D = 0\n",
                     radius, format_vec(r.point).c_str(), footprint.triangles.size());

    Image image = lobe_image(lobe, r.extent, r.res);
    if (cancel.load())
        throw Cancelled();

    PatternMeta meta;
    meta.scene = o.scene;
    meta.point = r.point;
    meta.dir = r.dir;
    meta.wavelength_m = r.wavelength;
    meta.sigma_m = r.sigma;
    meta.extent = r.extent;
    meta.res = r.res;
    meta.footprint_triangles = footprint.triangles.size();
    meta.samples = r.samples;
    meta.seed = r.seed;
    for (const float v : image.pixels)
        meta.peak_g = std::max(meta.peak_g, static_cast<double>(v));
    const DbRange range = r.db_range ? *r.db_range : default_db_range(image);
    if (!o.preview.empty())
        meta.preview_db_range = std::make_pair(range.lo, range.hi);
    if (!o.json.empty())
        meta.integral = integrate_over_disk(lobe);
    if (cancel.load())
        throw Cancelled();

    const diffraction::Aperture& a = lobe.aperture();
    image.metadata = {
        {"Software", std::string("fsdiff ") + version_string()},
        {"fsdiff:scene", o.scene},
        {"fsdiff:quantity", "g_xi = |psi_hat(xi)|^2 / P_A per unit xi-area (dimensionless)"},
        {"fsdiff:point_m", format_vec(r.point)},
        {"fsdiff:dir", format_vec(r.dir)},
        {"fsdiff:t", format_vec(a.t)},
        {"fsdiff:b", format_vec(a.b)},
        {"fsdiff:wavelength_m", format_number(r.wavelength)},
        {"fsdiff:sigma_m", format_number(r.sigma)},
        {"fsdiff:extent", format_number(r.extent)},
        {"fsdiff:D", format_number(lobe.diffracted_ratio())},
    };

    // All outputs appear together, or none: staged, then renamed.
    StagedOutputs staged;
    staged.add(o.output, [&](const std::string& tmp) { write_exr_file(image, o.output, tmp); });
    if (!o.preview.empty()) {
        const Image preview = db_preview(image, r.extent, range);
        staged.add(o.preview,
                   [&](const std::string& tmp) { write_png_file(preview, 0.0f, o.preview, tmp); });
    }
    if (!o.json.empty()) {
        const std::string text = lobe_json(lobe, meta).dump(2) + "\n";
        staged.add(o.json, [&](const std::string& tmp) { write_text(text, o.json, tmp); });
    }
    if (r.samples > 0)
        staged.add(o.samples_csv, [&](const std::string& tmp) {
            write_samples(lobe, r.samples, r.seed, o.samples_csv, tmp, cancel);
        });
    if (cancel.load())
        throw Cancelled();
    staged.commit();
    if (!o.quiet)
        std::fprintf(stderr,
                     "wrote %s (%dx%d, xi in [-%g, %g]^2, %zu edge pieces, P_A = %.4g, D = %.4g, "
                     "peak %.4g)\n",
                     o.output.c_str(), r.res, r.res, r.extent, r.extent, a.edges.size(),
                     lobe.intercepted_power(), lobe.diffracted_ratio(), meta.peak_g);
    return 0;
}

}  // namespace fsdiff::cli
