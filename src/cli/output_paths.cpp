#include "cli/output_paths.h"

#include <cstdio>
#include <filesystem>

#include "fsdiff/error.h"
#include "fsdiff/image_io.h"

namespace fsdiff::cli {

namespace fs = std::filesystem;

void require_extension(const std::string& option, const std::string& path, const std::string& ext) {
    if (fs::path(path).extension() != ext)
        throw Error(Error::Kind::Usage,
                    option + ": expected a " + ext + " file name, got '" + path + "'");
}

void add_output(std::vector<std::string>& outputs, const std::string& option,
                const std::string& path, const std::string& ext) {
    if (path.empty())
        return;
    require_extension(option, path, ext);
    outputs.push_back(path);
}

void check_output_paths(const std::vector<std::string>& outputs) {
    for (const auto& out : outputs)
        check_output_path(out);
}

std::shared_ptr<Scene> load_scene_for(const std::string& path,
                                      const std::vector<std::string>& outputs, bool quiet) {
    std::shared_ptr<Scene> scene = load_scene(path);
    if (!quiet)
        for (const auto& w : scene->summary().warnings)
            std::fprintf(stderr, "warning: %s\n", w.c_str());
    check_outputs_distinct(outputs, scene->input_files());
    return scene;
}

}  // namespace fsdiff::cli
