// Validation of the `extras.fsdiff` objects of a glTF file (the schema is
// documented in docs/SCENE_FORMAT.md). Each object is checked against a
// list of allowed keys: an unknown key, a wrong type or an impossible value
// is an input error naming the file, the JSON path and what was expected.
#pragma once

#include <tiny_gltf.h>

#include <array>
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

    /// Reads a nested object (an element of an array, say) with the same
    /// checks; `path` is its own JSON path.
    static ExtrasReader nested(std::string file, std::string path, const tinygltf::Value& object);

    std::optional<int> get_int(const std::string& key, int min, int max);
    std::optional<bool> get_bool(const std::string& key);
    /// A finite number in (min, max] if `exclusive_min`, else [min, max].
    std::optional<double> get_number(const std::string& key, double min, double max,
                                     bool exclusive_min = false);
    std::optional<std::string> get_string(const std::string& key);
    /// An array of `n` numbers (n <= 3), each in [min, max] (or (min, max]).
    std::optional<std::array<double, 3>> get_numbers(const std::string& key, std::size_t n,
                                                     double min, double max,
                                                     bool exclusive_min = false);
    /// An array of objects; read each with nested(file(), element_path(key, i), ...).
    const tinygltf::Value* get_object_array(const std::string& key);
    std::string element_path(const std::string& key, std::size_t i) const {
        return path_ + "." + key + "[" + std::to_string(i) + "]";
    }
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }  ///< JSON path of this object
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
    ExtrasReader() = default;
    const tinygltf::Value* member(const std::string& key);
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    std::string file_, path_;
    const tinygltf::Value* object_ = nullptr;
    std::vector<std::string> known_;
};

}  // namespace fsdiff
