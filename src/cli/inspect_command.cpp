#include "cli/inspect_command.h"

#include <cstdio>

#include "cli/output_paths.h"
#include "fsdiff/image_io.h"
#include "fsdiff/inspect.h"
#include "fsdiff/scene.h"

namespace fsdiff::cli {

CLI::App* add_inspect_command(CLI::App& app, InspectOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "inspect",
        "Print what a scene holds (meshes, triangles, welded vertices, feature, boundary and "
        "non-manifold edges, materials, lights, sensors, wavelength) and which effects a render "
        "will simulate, and why");
    cmd->add_option("scene", o.scene, "Scene file (.gltf or .glb)")->required()->type_name("FILE");
    cmd->add_option("--json", o.json, "Also write the same facts as JSON")->type_name("FILE.json");
    char factor[16];
    std::snprintf(factor, sizeof factor, "%g", kLobeWidthFactor);
    cmd->footer(
        "Diffraction visibility: the lobe's angular width is about " + std::string(factor) +
        " lambda / e_eff (S2.28), "
        "e_eff = min(e, 2 R_f) (one lobe sees no more of an edge than the beam's footprint), e "
        "the median length of the silhouette-candidate (boundary, non-manifold or feature) edges "
        "of the diffracting meshes; also given for the shortest and longest edge. It is compared "
        "with each sensor's angular resolution: a perspective camera's pixel subtends yfov / "
        "height (at the resolution render would use), an orthographic pixel (2 ymag / height) "
        "and an irradiance-plane cell (its smaller side) subtend their size over their distance "
        "to the centre of the diffracting meshes' bounding box. Diffraction is visible where the "
        "lobe is at least one pixel or cell wide. This is the width of the lobe's main peak: its "
        "tails, which carry power into geometric shadows, are not part of it.");
    return cmd;
}

int run_inspect(const InspectOptions& o) {
    std::vector<std::string> outputs;
    add_output(outputs, "--json", o.json, ".json");
    check_output_paths(outputs);
    // The report's warnings include the scene's.
    const std::shared_ptr<Scene> scene = load_scene_for(o.scene, outputs, true);
    const SceneReport report = inspect_scene(*scene, o.scene);
    for (const auto& w : report.warnings)
        std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!o.json.empty()) {
        const std::string text = scene_report_json(report);
        StagedOutputs staged;
        staged.add(o.json, [&](const std::string& tmp) { write_text_file(text, o.json, tmp); });
        staged.commit();
    }
    const std::string text = scene_report_text(report);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return 0;
}

}  // namespace fsdiff::cli
