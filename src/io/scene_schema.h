// Validation of the `extras.fsdiff` objects of a glTF file (the schema is
// documented in docs/SCENE_FORMAT.md). Each object is checked against a
// list of allowed keys: an unknown key, a wrong type or an impossible value
// is an input error naming the file, the JSON path and what was expected.
#pragma once

#include <tiny_gltf.h>

#include <optional>
#include <string>
#include <vector>

#include "core/math.h"

namespace fsdiff {

/// Reads typed fields out of one extras.fsdiff object, validating as it goes.
class ExtrasReader {
  public:
    /// `value` is the `extras` object (the reader looks inside its "fsdiff"
    /// member; other members of extras belong to other tools and are
    /// ignored). `path` is the JSON path of `extras`, e.g. "scenes[0].extras".
    ExtrasReader(std::string file, std::string path, const tinygltf::Value& extras);

    std::optional<int> get_int(const std::string& key, int min, int max);
    /// A string that must be one of `choices`.
    std::optional<std::string> get_choice(const std::string& key,
                                          const std::vector<std::string>& choices);
    /// An array of `n` integers, each in [min, max].
    std::optional<std::vector<int>> get_int_array(const std::string& key, std::size_t n, int min,
                                                  int max);
    /// An array of 3 numbers, each in [min, max].
    std::optional<vec3> get_vec3(const std::string& key, double min, double max);

    /// Call after reading every known key: any key not read is an error
    /// that lists the keys this object accepts.
    void reject_unknown_keys() const;

  private:
    const tinygltf::Value* member(const std::string& key);
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    std::string file_, path_;
    const tinygltf::Value* object_ = nullptr;
    std::vector<std::string> known_;
};

}  // namespace fsdiff
