#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "fsdiff/error.h"
#include "fsdiff/image_io.h"
#include "io/atomic_file.h"

namespace fsdiff {

namespace fs = std::filesystem;

std::string temporary_path_for(const std::string& path) {
    const fs::path p(path);
    return (p.parent_path() / ("." + p.stem().string() + ".partial-" + std::to_string(getpid()) +
                               p.extension().string()))
        .string();
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
    const std::string tmp = temporary_path_for(path);
    try {
        write(tmp);
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec)
            throw Error(Error::Kind::Runtime, path + ": cannot write: " + ec.message());
    } catch (...) {
        std::error_code ignore;
        fs::remove(tmp, ignore);
        throw;
    }
}

void check_output_path(const std::string& path) {
    const fs::path p(path);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error(Error::Kind::Runtime,
                    path + ": cannot write: directory " + dir.string() + " does not exist");
    if (access(dir.c_str(), W_OK) != 0)
        throw Error(Error::Kind::Runtime,
                    path + ": cannot write: directory " + dir.string() + " is not writable");
    if (fs::is_directory(p, ec))
        throw Error(Error::Kind::Runtime, path + ": cannot write: is a directory");
}

namespace {
std::string canonical(const std::string& path) {
    return fs::weakly_canonical(fs::absolute(path)).string();
}
}  // namespace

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

namespace {

void write_with_oiio(const std::string& path, const std::string& tmp, const OIIO::ImageSpec& spec,
                     OIIO::TypeDesc format, const void* data) {
    // The plugin is chosen from the final name; the bytes go to the temporary.
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        throw Error(Error::Kind::Runtime,
                    path + ": cannot write: no image writer for this extension");
    if (!out->open(tmp, spec) || !out->write_image(format, data) || !out->close())
        throw Error(Error::Kind::Runtime, path + ": cannot write: " + out->geterror());
}

}  // namespace

void write_exr_file(const Image& image, const std::string& format_name, const std::string& file) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels(), OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channel_names;
    spec.attribute("compression", "zip");
    for (const auto& [key, value] : image.metadata)
        spec.attribute(key, value);
    write_with_oiio(format_name, file, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void write_exr(const Image& image, const std::string& path) {
    write_atomically(path, [&](const std::string& tmp) { write_exr_file(image, path, tmp); });
}

namespace {
float srgb_encode(float linear) {
    if (!(linear > 0.0f))
        return 0.0f;
    if (linear >= 1.0f)
        return 1.0f;
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}
}  // namespace

void write_png_file(const Image& image, float exposure_stops, const std::string& format_name,
                    const std::string& file) {
    const float scale = std::exp2(exposure_stops);
    const int channels = std::min(image.channels(), 3);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(image.width) * image.height * 3);
    for (std::size_t i = 0; i < static_cast<std::size_t>(image.width) * image.height; ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = image.pixels[i * image.channels() + std::min(c, channels - 1)] * scale;
            bytes[i * 3 + c] = static_cast<unsigned char>(std::lround(srgb_encode(v) * 255.0f));
        }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    write_with_oiio(format_name, file, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

void write_png_preview(const Image& image, const std::string& path, float exposure_stops) {
    write_atomically(
        path, [&](const std::string& tmp) { write_png_file(image, exposure_stops, path, tmp); });
}

void write_text_file(const std::string& text, const std::string& format_name,
                     const std::string& file) {
    std::ofstream f(file);
    f << text;
    if (!f.flush())
        throw Error(Error::Kind::Runtime, format_name + ": cannot write");
}

StagedOutputs::~StagedOutputs() {
    for (const auto& [tmp, path] : staged_) {
        std::error_code ignore;
        fs::remove(tmp, ignore);
    }
}

void StagedOutputs::add(const std::string& path, const FileWriter& write) {
    const std::string tmp = temporary_path_for(path);
    staged_.emplace_back(tmp, path);  // registered first: removed even if write throws
    write(tmp);
}

void StagedOutputs::commit() {
    for (const auto& [tmp, path] : staged_) {
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec)
            throw Error(Error::Kind::Runtime, path + ": cannot write: " + ec.message());
    }
    staged_.clear();
}

Image read_image(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        throw Error(Error::Kind::Input, path + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    image.channel_names = spec.channelnames;
    image.pixels.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw Error(Error::Kind::Input, path + ": cannot read image: " + in->geterror());
    for (const auto& attr : spec.extra_attribs)
        image.metadata.emplace_back(attr.name().string(), attr.get_string());
    return image;
}

}  // namespace fsdiff
