#include "io/scene_schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/load_error.h"

namespace fsdiff {

namespace {
std::string describe(const tinygltf::Value& v) {
    if (v.IsBool())
        return v.Get<bool>() ? "true" : "false";
    if (v.IsInt())
        return std::to_string(v.Get<int>());
    if (v.IsNumber()) {
        std::ostringstream s;
        s << v.GetNumberAsDouble();
        return s.str();
    }
    if (v.IsString())
        return "\"" + v.Get<std::string>() + "\"";
    if (v.IsArray())
        return "an array of " + std::to_string(v.ArrayLen());
    if (v.IsObject())
        return "an object";
    return "null";
}
std::string range_text(double min, double max, bool exclusive_min = false) {
    std::ostringstream s;
    s.precision(15);  // integers up to 2^31 print in full, not as 1.67772e+07
    s << "in " << (exclusive_min ? "(" : "[") << min << ", " << max << "]";
    return s.str();
}
bool is_integer(const tinygltf::Value& v) {
    if (v.IsInt())
        return true;
    // JSON has one number type; 4.0 written by an exporter is still an integer.
    return v.IsNumber() && std::floor(v.GetNumberAsDouble()) == v.GetNumberAsDouble() &&
           std::abs(v.GetNumberAsDouble()) < 2147483647.0;
}
}  // namespace

ExtrasReader::ExtrasReader(std::string file, std::string path, const tinygltf::Value& extras)
    : file_(std::move(file)), path_(std::move(path) + ".fsdiff") {
    if (!extras.IsObject() || !extras.Has("fsdiff"))
        return;
    object_ = &extras.Get("fsdiff");
    if (!object_->IsObject())
        throw_input_error(file_, path_, "expected an object, got " + describe(*object_));
}

const tinygltf::Value* ExtrasReader::member(const std::string& key) {
    known_.push_back(key);
    if (!object_ || !object_->Has(key))
        return nullptr;
    return &object_->Get(key);
}

void ExtrasReader::fail(const std::string& key, const std::string& message) const {
    throw_input_error(file_, path_ + "." + key, message);
}

ExtrasReader ExtrasReader::nested(std::string file, std::string path,
                                  const tinygltf::Value& object) {
    ExtrasReader r;
    r.file_ = std::move(file);
    r.path_ = std::move(path);
    if (!object.IsObject())
        throw_input_error(r.file_, r.path_, "expected an object, got " + describe(object));
    r.object_ = &object;
    return r;
}

std::optional<bool> ExtrasReader::get_bool(const std::string& key) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    if (!v->IsBool())
        fail(key, "expected true or false, got " + describe(*v));
    return v->Get<bool>();
}

std::optional<double> ExtrasReader::get_number(const std::string& key, double min, double max,
                                               bool exclusive_min) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    const double x = v->IsNumber() ? v->GetNumberAsDouble() : 0.0;
    if (!v->IsNumber() || !std::isfinite(x) || x > max || x < min || (exclusive_min && x == min))
        fail(key,
             "expected a number " + range_text(min, max, exclusive_min) + ", got " + describe(*v));
    return x;
}

std::optional<std::string> ExtrasReader::get_string(const std::string& key) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    if (!v->IsString() || v->Get<std::string>().empty())
        fail(key, "expected a non-empty string, got " + describe(*v));
    return v->Get<std::string>();
}

std::optional<std::array<double, 3>> ExtrasReader::get_numbers(const std::string& key,
                                                               std::size_t n, double min,
                                                               double max, bool exclusive_min) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    const std::string expected = "expected an array of " + std::to_string(n) + " numbers " +
                                 range_text(min, max, exclusive_min);
    if (!v->IsArray() || v->ArrayLen() != n)
        fail(key, expected + ", got " + describe(*v));
    std::array<double, 3> out{0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
        const tinygltf::Value& e = v->Get(static_cast<int>(i));
        const double x = e.IsNumber() ? e.GetNumberAsDouble() : 0.0;
        if (!e.IsNumber() || !std::isfinite(x) || x < min || x > max || (exclusive_min && x == min))
            fail(key + "[" + std::to_string(i) + "]", expected + ", got " + describe(e));
        out[i] = x;
    }
    return out;
}

const tinygltf::Value* ExtrasReader::get_object_array(const std::string& key) {
    const tinygltf::Value* v = member(key);
    if (v && !v->IsArray())
        fail(key, "expected an array of objects, got " + describe(*v));
    return v;
}

std::optional<int> ExtrasReader::get_int(const std::string& key, int min, int max) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    if (!is_integer(*v) || v->GetNumberAsDouble() < min || v->GetNumberAsDouble() > max)
        fail(key, "expected an integer " + range_text(min, max) + ", got " + describe(*v));
    return static_cast<int>(v->GetNumberAsDouble());
}

std::optional<std::string> ExtrasReader::get_choice(const std::string& key,
                                                    const std::vector<std::string>& choices) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    std::string expected;
    for (const auto& c : choices)
        expected += (expected.empty() ? "\"" : ", \"") + c + "\"";
    if (v->IsString())
        for (const auto& c : choices)
            if (v->Get<std::string>() == c)
                return c;
    fail(key, "expected one of " + expected + ", got " + describe(*v));
}

std::optional<std::vector<int>> ExtrasReader::get_int_array(const std::string& key, std::size_t n,
                                                            int min, int max) {
    const tinygltf::Value* v = member(key);
    if (!v)
        return std::nullopt;
    const std::string expected =
        "expected an array of " + std::to_string(n) + " integers " + range_text(min, max);
    if (!v->IsArray() || v->ArrayLen() != n)
        fail(key, expected + ", got " + describe(*v));
    std::vector<int> out;
    for (std::size_t i = 0; i < n; ++i) {
        const tinygltf::Value& e = v->Get(static_cast<int>(i));
        if (!is_integer(e) || e.GetNumberAsDouble() < min || e.GetNumberAsDouble() > max)
            fail(key + "[" + std::to_string(i) + "]", expected + ", got " + describe(e));
        out.push_back(static_cast<int>(e.GetNumberAsDouble()));
    }
    return out;
}

std::optional<vec3> ExtrasReader::get_vec3(const std::string& key, double min, double max) {
    const auto v = get_numbers(key, 3, min, max);
    if (!v)
        return std::nullopt;
    return vec3(static_cast<float>((*v)[0]), static_cast<float>((*v)[1]),
                static_cast<float>((*v)[2]));
}

void ExtrasReader::reject_unknown_keys() const {
    if (!object_)
        return;
    for (const std::string& key : object_->Keys()) {
        if (std::find(known_.begin(), known_.end(), key) != known_.end())
            continue;
        std::string allowed;
        for (const auto& k : known_)
            allowed += (allowed.empty() ? "" : ", ") + k;
        fail(key, "unknown key; expected one of: " + (allowed.empty() ? "(none)" : allowed));
    }
}

}  // namespace fsdiff
