#include "cli/output_paths.h"

#include <filesystem>

#include "fsdiff/error.h"

namespace fsdiff::cli {

namespace fs = std::filesystem;

namespace {
std::string canonical(const std::string& path) {
    return fs::weakly_canonical(fs::absolute(path)).string();
}
}  // namespace

void require_extension(const std::string& option, const std::string& path, const std::string& ext) {
    if (fs::path(path).extension() != ext)
        throw Error(Error::Kind::Usage,
                    option + ": expected a " + ext + " file name, got '" + path + "'");
}

void check_outputs_distinct(const std::vector<std::string>& outputs,
                            const std::vector<std::string>& inputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const std::string c = canonical(outputs[i]);
        for (const auto& in : inputs)
            if (c == canonical(in))
                throw Error(Error::Kind::Usage,
                            outputs[i] +
                                ": output path is an input of the scene; refusing to overwrite it");
        for (std::size_t j = 0; j < i; ++j)
            if (c == canonical(outputs[j]))
                throw Error(Error::Kind::Usage,
                            outputs[i] + ": the same file is given for two outputs");
    }
}

}  // namespace fsdiff::cli
