#include <nlohmann/json.hpp>

#include "fsdiff/render.h"
#include "fsdiff/version.h"

namespace fsdiff {

std::string render_stats_json(const RenderStats& s, const std::string& scene_name) {
    nlohmann::ordered_json j;
    j["fsdiff_version"] = version_string();
    j["scene"] = scene_name;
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
                      {"no_exit_point", d.no_exit_point},
                      {"relayed_continuations", d.relayed}};
        j["lobe_seconds"] = {{"footprint_query", d.query_seconds},
                             {"construction", d.build_seconds},
                             {"eval_and_sample", d.eval_seconds}};
    }
    j["invalid_samples"] = s.invalid_samples;
    if (s.sample_mean > 0.0)
        j["sample_max_over_mean"] = s.sample_max / s.sample_mean;
    // The share of the image each strategy carried (fsdiff/render.h).
    const double carried =
        s.carried_cell_light + s.carried_paths + s.carried_connections + s.carried_light_paths;
    if (carried > 0.0)
        j["carried"] = {{"cell_light", s.carried_cell_light / carried},
                        {"paths", s.carried_paths / carried},
                        {"connections", s.carried_connections / carried},
                        {"light_paths", s.carried_light_paths / carried}};
    const double t = s.render_seconds > 0 ? s.render_seconds : 1e-9;
    j["samples_per_second"] = static_cast<double>(s.samples) / t;
    j["rays_per_second"] = static_cast<double>(s.rays()) / t;
    return j.dump(2) + "\n";
}

}  // namespace fsdiff
