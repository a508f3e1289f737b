// glTF 2.0 loading: tinygltf parses, this file validates everything the
// renderer relies on and converts it into detail::SceneData. Every problem is
// reported as one line naming the file and the JSON path (io/load_error.h).
#include <tiny_gltf.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <set>

#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "io/load_error.h"
#include "io/scene_schema.h"
#include "render/scene_data.h"
#include "shaders/registry.h"

namespace fsdiff {

namespace {

namespace fs = std::filesystem;

// Extensions whose meaning fsdiff implements. A file may *use* others (they
// are ignored with a warning), but one that *requires* another is refused.
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
    "KHR_materials_emissive_strength"};

// glTF gives punctual lights in candela (point, spot) and lux (directional).
// fsdiff renders radiometric quantities; like Blender's exporter it converts
// with the luminous efficacy of 555 nm light, 683 lm/W.
constexpr double kLumensPerWatt = 683.0;

// Largest world coordinate accepted (m): float keeps ~0.1 m resolution at
// 1e15 m, and Embree refuses rays beyond ~1.8e18.
constexpr double kMaxCoordinate = 1e15;

// Image data is never needed (textures are not supported); skip decoding.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;
}

constexpr int kMaxJsonDepth = 256;

// Deepest nesting of [ and { outside strings.
int json_nesting_depth(const char* text, std::size_t size) {
    int depth = 0, deepest = 0;
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < size; ++i) {
        const char c = text[i];
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

std::string first_lines(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
        text.pop_back();
    for (char& c : text)
        if (c == '\n')
            c = ';';
    return text;
}

class Loader {
  public:
    explicit Loader(std::string path) : path_(std::move(path)) {}

    std::unique_ptr<detail::SceneData> load();

  private:
    void parse();
    void check_extensions();
    void read_materials();
    void visit_node(int node_index, const dmat4& parent, int depth);
    void add_mesh(int mesh_index, const dmat4& world, const std::string& node_path);
    void add_camera(int camera_index, const dmat4& world, const tinygltf::Node& node);
    void add_light(int light_index, const dmat4& world, const std::string& node_path);
    void read_scene_extras(const tinygltf::Scene& scene, int scene_index);
    void read_diffraction_parameters(ExtrasReader& extras);
    void read_irradiance_plane(ExtrasReader reader);

    // Accessor reading with full bounds checks.
    struct AccessorView {
        const unsigned char* data;
        std::size_t stride, count;
        int component_type, type;
    };
    AccessorView view(int accessor_index, const std::string& what);
    std::vector<vec3> read_positions(int accessor_index, const dmat4& world, const std::string& at);
    std::vector<std::uint32_t> read_indices(int accessor_index, const std::string& at);

    [[noreturn]] void fail(const std::string& location, const std::string& message) const {
        throw_input_error(path_, location, message);
    }
    void warn(const std::string& message) {
        data_->summary.warnings.push_back(path_ + ": " + message);
    }

    std::string path_;
    tinygltf::Model model_;
    std::unique_ptr<detail::SceneData> data_;
    int default_material_ = -1;
    std::set<int> visited_;  // nodes seen in the hierarchy walk
    // W per photometric unit of KHR_lights_punctual (docs/SCENE_FORMAT.md).
    double light_unit_scale_ = 1.0 / kLumensPerWatt;
};

void Loader::parse() {
    std::error_code ec;
    if (!fs::exists(path_, ec))
        fail("", "no such file");
    if (fs::is_directory(path_, ec))
        fail("", "is a directory, expected a .gltf or .glb file");
    // The file is read once; tinygltf parses it from memory.
    std::ifstream in(path_, std::ios::binary);
    if (!in)
        fail("", "cannot be opened for reading");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
        fail("", "cannot be read");
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        fail("", "larger than 4 GiB, which tinygltf cannot parse");
    const bool binary = bytes.compare(0, 4, "glTF") == 0;
    const std::string ext = fs::path(path_).extension().string();
    if (ext == ".glb" && !binary)
        fail("", "not a binary glTF file (no 'glTF' magic at offset 0)");
    std::size_t json_begin = 0, json_size = bytes.size();
    if (binary && bytes.size() >= 20) {  // GLB: 12-byte header, then the JSON chunk
        // tinygltf only says "Invalid glTF binary" for a cut-off file; say what is wrong.
        std::uint32_t declared = 0, chunk_length = 0;
        std::memcpy(&declared, bytes.data() + 8, 4);
        std::memcpy(&chunk_length, bytes.data() + 12, 4);
        if (bytes.size() < declared)
            fail("", "truncated binary glTF: the header declares " + std::to_string(declared) +
                         " bytes, the file has " + std::to_string(bytes.size()));
        json_begin = 20;
        json_size = std::min<std::size_t>(chunk_length, bytes.size() - 20);
    }
    // The JSON parser inside tinygltf recurses once per nesting level; a
    // hostile file nested 10^5 deep would overflow the stack. Real glTF
    // nests a dozen levels.
    if (json_nesting_depth(bytes.data() + json_begin, json_size) > kMaxJsonDepth)
        fail("", "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");

    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(skip_image, nullptr);
    std::string err, warn_text;
    // External buffers are found relative to the file (tinygltf wants an absolute directory).
    const std::string base_dir = fs::absolute(path_).parent_path().string();
    const auto size = static_cast<unsigned int>(bytes.size());
    const bool ok =
        binary ? gltf.LoadBinaryFromMemory(&model_, &err, &warn_text,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           size, base_dir)
               : gltf.LoadASCIIFromString(&model_, &err, &warn_text, bytes.data(), size, base_dir);
    if (!ok)
        fail("", "not a valid glTF 2.0 file: " + first_lines(err.empty() ? warn_text : err));
}

void Loader::check_extensions() {
    for (const std::string& ext : model_.extensionsRequired)
        if (!kSupportedExtensions.count(ext))
            fail("extensionsRequired",
                 "extension '" + ext + "' is required by the file but not supported by fsdiff");
    for (const std::string& ext : model_.extensionsUsed)
        if (!kSupportedExtensions.count(ext))
            warn("extension '" + ext + "' is ignored");
}

double number_member(const tinygltf::Value& obj, const char* key, double fallback) {
    if (obj.IsObject() && obj.Has(key) && obj.Get(key).IsNumber())
        return obj.Get(key).GetNumberAsDouble();
    return fallback;
}

void Loader::read_materials() {
    bool textures_warned = false;
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
        const tinygltf::Material& m = model_.materials[i];
        const std::string at = "materials[" + std::to_string(i) + "]";
        MaterialParams p;
        const auto& pbr = m.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() >= 3)
            p.base_color =
                vec3(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]);
        p.metallic = static_cast<float>(pbr.metallicFactor);
        p.roughness = static_cast<float>(pbr.roughnessFactor);
        if (!is_finite(p.base_color) || glm::any(glm::lessThan(p.base_color, vec3(0.0f))) ||
            glm::any(glm::greaterThan(p.base_color, vec3(1.0f))))
            fail(at + ".pbrMetallicRoughness.baseColorFactor", "expected components in [0, 1]");
        if (!(p.metallic >= 0.0f && p.metallic <= 1.0f))
            fail(at + ".pbrMetallicRoughness.metallicFactor", "expected a number in [0, 1]");
        if (!(p.roughness >= 0.0f && p.roughness <= 1.0f))
            fail(at + ".pbrMetallicRoughness.roughnessFactor", "expected a number in [0, 1]");
        if (auto it = m.extensions.find("KHR_materials_transmission"); it != m.extensions.end()) {
            p.transmission =
                static_cast<float>(number_member(it->second, "transmissionFactor", 0.0));
            if (!(p.transmission >= 0.0f && p.transmission <= 1.0f))
                fail(at + ".extensions.KHR_materials_transmission.transmissionFactor",
                     "expected a number in [0, 1]");
        }
        if (auto it = m.extensions.find("KHR_materials_ior"); it != m.extensions.end()) {
            p.ior = static_cast<float>(number_member(it->second, "ior", 1.5));
            if (!(p.ior >= 1.0f && p.ior <= 10.0f))
                fail(at + ".extensions.KHR_materials_ior.ior", "expected a number in [1, 10]");
        }
        detail::Material mat;
        mat.name = m.name.empty() ? at : m.name;
        mat.double_sided = m.doubleSided;
        if (m.emissiveFactor.size() == 3)
            mat.emission = vec3(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]);
        float strength = 1.0f;
        if (auto it = m.extensions.find("KHR_materials_emissive_strength");
            it != m.extensions.end()) {
            strength = static_cast<float>(number_member(it->second, "emissiveStrength", 1.0));
            if (!(strength >= 0.0f) || !std::isfinite(strength))
                fail(at + ".extensions.KHR_materials_emissive_strength.emissiveStrength",
                     "expected a finite number >= 0");
        }
        if (!is_finite(mat.emission) || glm::any(glm::lessThan(mat.emission, vec3(0.0f))))
            fail(at + ".emissiveFactor", "expected components >= 0");
        mat.emission *= strength;
        if (!textures_warned &&
            (pbr.baseColorTexture.index >= 0 || pbr.metallicRoughnessTexture.index >= 0 ||
             m.emissiveTexture.index >= 0 || m.normalTexture.index >= 0)) {
            warn("textures are ignored (fsdiff uses the material factors only)");
            textures_warned = true;
        }
        ExtrasReader extras(path_, at + ".extras", m.extras);
        mat.diffraction = extras.get_bool("diffraction").value_or(false);
        extras.reject_unknown_keys();
        mat.bsdf = make_bsdf(p);
        mat.reflectance_hint = mat.bsdf->reflectance_hint();
        data_->materials.push_back(std::move(mat));
    }
}

dmat4 node_matrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16)
        return glm::make_mat4(node.matrix.data());  // column-major, like glTF
    dmat4 m(1.0);
    if (node.translation.size() == 3)
        m = glm::translate(
            m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) {
        // glTF stores quaternions as (x, y, z, w); GLM's constructor takes (w, x, y, z).
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (node.scale.size() == 3)
        m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

Loader::AccessorView Loader::view(int accessor_index, const std::string& what) {
    const std::string at = "accessors[" + std::to_string(accessor_index) + "]";
    if (accessor_index < 0 || static_cast<std::size_t>(accessor_index) >= model_.accessors.size())
        fail(what, "accessor index " + std::to_string(accessor_index) + " out of range");
    const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(accessor_index)];
    if (a.sparse.isSparse)
        fail(at, "sparse accessors are not supported");
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
        fail(at + ".bufferView", "expected a valid bufferView index");
    const tinygltf::BufferView& bv = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model_.buffers.size())
        fail("bufferViews[" + std::to_string(a.bufferView) + "].buffer",
             "expected a valid buffer index");
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<std::size_t>(bv.buffer)];
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    const int component_size =
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    if (components <= 0 || component_size <= 0)
        fail(at, "unknown type or componentType");
    const std::size_t element =
        static_cast<std::size_t>(components) * static_cast<std::size_t>(component_size);
    const std::size_t stride = bv.byteStride ? bv.byteStride : element;
    const std::string view_at = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (stride < element)
        fail(view_at + ".byteStride", "byteStride " + std::to_string(stride) +
                                          " is smaller than the element size " +
                                          std::to_string(element) + " of " + at);
    // Every comparison is arranged so that no sum can wrap around.
    const std::size_t size = buffer.data.size();
    if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
        fail(view_at, "runs past the end of buffer " + std::to_string(bv.buffer) + " (offset " +
                          std::to_string(bv.byteOffset) + " + length " +
                          std::to_string(bv.byteLength) + " > " + std::to_string(size) + " bytes)");
    if (a.count > 0 && (a.byteOffset > bv.byteLength || element > bv.byteLength - a.byteOffset ||
                        a.count - 1 > (bv.byteLength - a.byteOffset - element) / stride))
        fail(at, "count " + std::to_string(a.count) + " with stride " + std::to_string(stride) +
                     " from offset " + std::to_string(a.byteOffset) +
                     " runs past the end of bufferView " + std::to_string(a.bufferView) + " (" +
                     std::to_string(bv.byteLength) + " bytes)");
    return {buffer.data.data() + bv.byteOffset + a.byteOffset, stride, a.count, a.componentType,
            a.type};
}

std::vector<vec3> Loader::read_positions(int accessor_index, const dmat4& world,
                                         const std::string& at) {
    const AccessorView v = view(accessor_index, at);
    if (v.type != TINYGLTF_TYPE_VEC3 || v.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail("accessors[" + std::to_string(accessor_index) + "]",
             "POSITION must be a FLOAT VEC3 accessor");
    std::vector<vec3> out(v.count);
    for (std::size_t i = 0; i < v.count; ++i) {
        float p[3];
        std::memcpy(p, v.data + i * v.stride, sizeof(p));
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            fail("accessors[" + std::to_string(accessor_index) + "]",
                 "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
        const glm::dvec3 w = glm::dvec3(world * glm::dvec4(p[0], p[1], p[2], 1.0));
        // Beyond this, ray tracing in float (Embree) is meaningless and unsafe.
        if (!(glm::all(glm::lessThan(glm::abs(w), glm::dvec3(kMaxCoordinate)))))
            fail(at, "vertex " + std::to_string(i) +
                         " lies beyond 1e15 m from the origin (node transform and position)");
        out[i] = vec3(w);
    }
    return out;
}

std::vector<std::uint32_t> Loader::read_indices(int accessor_index, const std::string& at) {
    const AccessorView v = view(accessor_index, at);
    if (v.type != TINYGLTF_TYPE_SCALAR)
        fail(at, "indices must be a SCALAR accessor");
    std::vector<std::uint32_t> out(v.count);
    for (std::size_t i = 0; i < v.count; ++i) {
        const unsigned char* e = v.data + i * v.stride;
        switch (v.component_type) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                out[i] = *e;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t x;
                std::memcpy(&x, e, 2);
                out[i] = x;
                break;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                std::memcpy(&out[i], e, 4);
                break;
            default:
                fail(at, "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        }
    }
    return out;
}

const char* mode_name(int mode) {
    switch (mode) {
        case 0:
            return "POINTS";
        case 1:
            return "LINES";
        case 2:
            return "LINE_LOOP";
        case 3:
            return "LINE_STRIP";
        case 5:
            return "TRIANGLE_STRIP";
        case 6:
            return "TRIANGLE_FAN";
        default:
            return "unknown";
    }
}

void Loader::add_mesh(int mesh_index, const dmat4& world, const std::string& node_path) {
    if (mesh_index < 0 || static_cast<std::size_t>(mesh_index) >= model_.meshes.size())
        fail(node_path + ".mesh", "mesh index " + std::to_string(mesh_index) + " out of range");
    const tinygltf::Mesh& gm = model_.meshes[static_cast<std::size_t>(mesh_index)];
    // A mirroring transform turns counter-clockwise into clockwise (glTF 3.7.4).
    const bool flip = glm::determinant(dmat4(world)) < 0.0;
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
        const tinygltf::Primitive& prim = gm.primitives[pi];
        const std::string at =
            "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(pi) + "]";
        if (prim.mode < -1)
            fail(at + ".mode", "negative primitive mode " + std::to_string(prim.mode));
        if (prim.indices < -1)
            fail(at + ".indices", "negative accessor index " + std::to_string(prim.indices));
        if (prim.material < -1)
            fail(at + ".material", "negative material index " + std::to_string(prim.material));
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES)
            fail(at + ".mode", std::string("primitive mode ") + std::to_string(mode) + " (" +
                                   mode_name(mode) + ") is not supported; expected 4 (TRIANGLES)");
        const auto pos = prim.attributes.find("POSITION");
        if (pos == prim.attributes.end())
            fail(at + ".attributes", "no POSITION attribute");
        Mesh mesh;
        mesh.name = (gm.name.empty() ? "meshes[" + std::to_string(mesh_index) + "]" : gm.name) +
                    "/" + std::to_string(pi);
        mesh.positions = read_positions(pos->second, world, at + ".attributes.POSITION");
        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            indices = read_indices(prim.indices, at + ".indices");
        } else {
            indices.resize(mesh.positions.size());
            for (std::size_t i = 0; i < indices.size(); ++i)
                indices[i] = static_cast<std::uint32_t>(i);
        }
        if (indices.size() % 3 != 0)
            fail(at, std::to_string(indices.size()) + " indices is not a multiple of 3");
        std::size_t skipped = 0;
        for (std::size_t i = 0; i < indices.size(); i += 3) {
            glm::uvec3 t(indices[i], indices[i + 1], indices[i + 2]);
            for (int k = 0; k < 3; ++k)
                if (t[k] >= mesh.positions.size())
                    fail(at + ".indices", "index " + std::to_string(t[k]) + " at position " +
                                              std::to_string(i + static_cast<std::size_t>(k)) +
                                              " is out of range (" +
                                              std::to_string(mesh.positions.size()) + " vertices)");
            if (flip)
                std::swap(t.y, t.z);
            // In double: a float cross product overflows for edges over ~4e9 m.
            const glm::dvec3 n = glm::cross(glm::dvec3(mesh.positions[t.y] - mesh.positions[t.x]),
                                            glm::dvec3(mesh.positions[t.z] - mesh.positions[t.x]));
            const double len2 = glm::dot(n, n);
            if (!(len2 > 0.0) || !std::isfinite(len2)) {
                ++skipped;
                continue;
            }
            mesh.triangles.push_back(t);
        }
        data_->summary.degenerate_skipped += skipped;
        if (prim.material >= 0) {
            if (static_cast<std::size_t>(prim.material) >= data_->materials.size())
                fail(at + ".material",
                     "material index " + std::to_string(prim.material) + " out of range");
            mesh.material = prim.material;
        } else {
            if (default_material_ < 0) {
                // glTF's default material is a rough white metal; a grey diffuse
                // is what users of other renderers expect (docs/SCENE_FORMAT.md).
                detail::Material mat;
                mat.name = "default";
                mat.bsdf = make_lambert(Spectrum(0.5f));
                mat.reflectance_hint = mat.bsdf->reflectance_hint();
                default_material_ = static_cast<int>(data_->materials.size());
                data_->materials.push_back(std::move(mat));
            }
            mesh.material = default_material_;
        }
        if (!mesh.triangles.empty())
            data_->meshes.push_back(std::move(mesh));
    }
}

void Loader::add_camera(int camera_index, const dmat4& world, const tinygltf::Node& node) {
    const std::string at = "cameras[" + std::to_string(camera_index) + "]";
    if (camera_index < 0 || static_cast<std::size_t>(camera_index) >= model_.cameras.size())
        fail(at, "camera index out of range");
    const tinygltf::Camera& gc = model_.cameras[static_cast<std::size_t>(camera_index)];
    CameraDesc c;
    c.name = !gc.name.empty() ? gc.name : (!node.name.empty() ? node.name : at);
    c.node_name = node.name;
    // Keep rotation and translation only: glTF forbids scaling cameras, but
    // exporters sometimes leave a uniform scale on the node.
    const glm::dvec3 x0 = glm::dvec3(world[0]), y0 = glm::dvec3(world[1]);
    const glm::dvec3 y1 = y0 - glm::dot(y0, x0) / glm::dot(x0, x0) * x0;
    const glm::dvec3 origin = glm::dvec3(world[3]);
    if (!(glm::length(x0) > 1e-12 && glm::length(y1) > 1e-12 * glm::length(y0) &&
          glm::length(y0) > 1e-12) ||
        !std::isfinite(glm::length(x0) + glm::length(y0)))
        fail(at, "the transform of node '" + node.name + "' is degenerate (zero scale or NaN)");
    if (!glm::all(glm::lessThan(glm::abs(origin), glm::dvec3(kMaxCoordinate))))
        fail(at, "the camera lies beyond 1e15 m from the origin");
    const glm::dvec3 x = glm::normalize(x0), y = glm::normalize(y1);
    const glm::dvec3 z = glm::cross(x, y);
    dmat4 rigid(1.0);
    rigid[0] = glm::dvec4(x, 0);
    rigid[1] = glm::dvec4(y, 0);
    rigid[2] = glm::dvec4(z, 0);
    rigid[3] = world[3];
    c.to_world = mat4(rigid);
    if (gc.type == "perspective") {
        c.yfov = static_cast<float>(gc.perspective.yfov);
        c.aspect = static_cast<float>(gc.perspective.aspectRatio);
        if (gc.perspective.aspectRatio != 0.0 && !(c.aspect >= 1e-3f && c.aspect <= 1e3f))
            fail(at + ".perspective.aspectRatio", "expected a number in [0.001, 1000]");
        c.znear = static_cast<float>(gc.perspective.znear);
        if (!(c.yfov > 0.0f && c.yfov < kPi))
            fail(at + ".perspective.yfov", "expected a number in (0, pi)");
    } else if (gc.type == "orthographic") {
        c.orthographic = true;
        c.xmag = static_cast<float>(std::abs(gc.orthographic.xmag));
        c.ymag = static_cast<float>(std::abs(gc.orthographic.ymag));
        c.znear = static_cast<float>(gc.orthographic.znear);
        if (!(c.xmag > 0.0f && c.ymag > 0.0f) ||
            !(c.xmag / c.ymag >= 1e-3f && c.xmag / c.ymag <= 1e3f))
            fail(at + ".orthographic", "xmag and ymag must be non-zero");
    } else {
        fail(at + ".type", "expected \"perspective\" or \"orthographic\", got \"" + gc.type + "\"");
    }
    if (!(c.znear >= 0.0f) || !std::isfinite(c.znear))
        c.znear = 0.0f;
    data_->cameras.push_back(c);
}

void Loader::add_light(int light_index, const dmat4& world, const std::string& node_path) {
    const std::string at =
        "extensions.KHR_lights_punctual.lights[" + std::to_string(light_index) + "]";
    if (light_index < 0 || static_cast<std::size_t>(light_index) >= model_.lights.size())
        fail(node_path + ".extensions.KHR_lights_punctual.light", "light index out of range");
    const tinygltf::Light& gl = model_.lights[static_cast<std::size_t>(light_index)];
    Spectrum color(1.0f);
    if (gl.color.size() == 3)
        color = vec3(gl.color[0], gl.color[1], gl.color[2]);
    if (!is_finite(color) || glm::any(glm::lessThan(color, vec3(0.0f))))
        fail(at + ".color", "expected components >= 0");
    if (!(gl.intensity >= 0.0) || !std::isfinite(gl.intensity))
        fail(at + ".intensity", "expected a finite number >= 0");
    const Spectrum value = color * static_cast<float>(gl.intensity * light_unit_scale_);
    if (!is_finite(value))
        fail(at + ".intensity", "color x intensity overflows single precision");
    const glm::dvec3 position_d = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    if (!glm::all(glm::lessThan(glm::abs(position_d), glm::dvec3(kMaxCoordinate))))
        fail(node_path, "the light lies beyond 1e15 m from the origin");
    const vec3 position = vec3(position_d);
    // Punctual lights shine down their local -Z axis.
    const glm::dvec3 axis_d = glm::dvec3(world * glm::dvec4(0, 0, -1, 0));
    if (!(glm::length(axis_d) > 1e-12) || !std::isfinite(glm::length(axis_d)))
        fail(node_path, "the transform of the light's node is degenerate (zero scale or NaN)");
    const vec3 axis = vec3(glm::normalize(axis_d));
    if (gl.range > 0.0)
        warn(at + ": range is ignored (lights follow the inverse-square law)");
    if (gl.type == "point") {
        data_->lights.push_back(make_point_light(position, value));
        ++data_->summary.point_lights;
    } else if (gl.type == "spot") {
        const float inner = static_cast<float>(gl.spot.innerConeAngle);
        const float outer = static_cast<float>(gl.spot.outerConeAngle);
        if (!(inner >= 0.0f && inner < outer && outer <= 0.5f * kPi))
            fail(at + ".spot", "expected 0 <= innerConeAngle < outerConeAngle <= pi/2");
        data_->lights.push_back(make_spot_light(position, axis, value, inner, outer));
        ++data_->summary.spot_lights;
    } else if (gl.type == "directional") {
        data_->lights.push_back(make_directional_light(axis, value));
        ++data_->summary.directional_lights;
    } else {
        fail(at + ".type",
             "expected \"point\", \"spot\" or \"directional\", got \"" + gl.type + "\"");
    }
}

void Loader::visit_node(int node_index, const dmat4& parent, int depth) {
    const std::string at = "nodes[" + std::to_string(node_index) + "]";
    if (node_index < 0 || static_cast<std::size_t>(node_index) >= model_.nodes.size())
        fail(at, "node index out of range");
    // glTF node graphs are trees: a node with two parents (or a cycle) would
    // be instanced repeatedly, exponentially often in the worst case.
    if (!visited_.insert(node_index).second)
        fail(at, "the node appears twice in the hierarchy (more than one parent, or a cycle)");
    if (depth > 1024)
        fail(at, "node hierarchy deeper than 1024");
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(node_index)];
    const dmat4 world = parent * node_matrix(node);
    ExtrasReader extras(path_, at + ".extras", node.extras);
    extras.reject_unknown_keys();
    if (node.mesh < -1)
        fail(at + ".mesh", "negative mesh index " + std::to_string(node.mesh));
    if (node.camera < -1)
        fail(at + ".camera", "negative camera index " + std::to_string(node.camera));
    if (node.mesh >= 0)
        add_mesh(node.mesh, world, at);
    if (node.camera >= 0)
        add_camera(node.camera, world, node);
    if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end()) {
        const tinygltf::Value& v = it->second;
        if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsInt())
            fail(at + ".extensions.KHR_lights_punctual",
                 "expected an object with an integer 'light'");
        add_light(v.Get("light").Get<int>(), world, at);
    }
    for (int child : node.children)
        visit_node(child, world, depth + 1);
}

void Loader::read_diffraction_parameters(ExtrasReader& extras) {
    DiffractionParameters& dp = data_->defaults.diffraction;
    const auto wavelength = extras.get_number("wavelength", 0.0, kMaxWavelength_m, true);
    const auto frequency = extras.get_number("frequency", kMinFrequency_hz, kMaxFrequency_hz);
    if (wavelength && frequency)
        fail(extras.path(), "give wavelength or frequency, not both");
    if (wavelength)
        dp.wavelength_m = *wavelength;
    if (frequency)
        dp.wavelength_m = wavelength_of_frequency(*frequency);
    dp.sigma_wavelengths = extras.get_number("sigma_wavelengths", 0.0,
                                             DiffractionParameters::kMaxSigmaWavelengths, true);
    dp.footprint_sigmas = extras.get_number("footprint_sigmas", 0.0, 100.0, true);
    dp.max_edge_over_sigma = extras.get_number("max_edge_over_sigma", 0.0, 100.0, true);
    dp.max_subdivision_depth = extras.get_int("max_subdivision_depth", 0, 12);
    dp.far_field_wavelengths = extras.get_number("far_field_wavelengths", 0.0, 1e9);
    dp.max_diffractions = extras.get_int("max_diffractions", 0, kMaxDepth);
}

void Loader::read_irradiance_plane(ExtrasReader r) {
    IrradiancePlaneDesc plane;
    const auto name = r.get_string("name");
    const auto center = r.get_numbers("center", 3, -1e30, 1e30);
    const auto normal = r.get_numbers("normal", 3, -1e30, 1e30);
    const auto up = r.get_numbers("up", 3, -1e30, 1e30);
    const auto size = r.get_numbers("size", 2, 0.0, 1e30, true);
    const auto cells = r.get_int_array("cells", 2, 1, kMaxResolution);
    plane.hemisphere = r.get_bool("hemisphere").value_or(false);
    plane.light_tracing = r.get_bool("light_tracing").value_or(false);
    r.reject_unknown_keys();
    const auto require = [&](bool present, const char* key) {
        if (!present)
            fail(r.path() + "." + key,
                 "missing (an irradiance plane needs name, center, "
                 "normal, up, size and cells)");
    };
    require(name.has_value(), "name");
    require(center.has_value(), "center");
    require(normal.has_value(), "normal");
    require(up.has_value(), "up");
    require(size.has_value(), "size");
    require(cells.has_value(), "cells");
    const glm::dvec3 n((*normal)[0], (*normal)[1], (*normal)[2]);
    const glm::dvec3 u((*up)[0], (*up)[1], (*up)[2]);
    if (!(glm::length(n) > 0.0))
        fail(r.path() + ".normal", "expected a non-zero vector");
    if (!(glm::length(u) > 0.0))
        fail(r.path() + ".up", "expected a non-zero vector");
    if (!(glm::length(glm::cross(n, u)) > 1e-6 * glm::length(n) * glm::length(u)))
        fail(r.path() + ".up", "expected a vector not parallel to normal");
    for (const auto& other : data_->irradiance_planes)
        if (other.name == *name)
            fail(r.path() + ".name", "a second irradiance plane named '" + *name + "'");
    // Stored orthonormal: up is made perpendicular to the normal.
    const glm::dvec3 nn = glm::normalize(n);
    const glm::dvec3 uu = glm::normalize(u - glm::dot(u, nn) * nn);
    plane.name = *name;
    plane.center = *center;
    plane.normal = {nn.x, nn.y, nn.z};
    plane.up = {uu.x, uu.y, uu.z};
    plane.size = {(*size)[0], (*size)[1]};
    plane.cells = {(*cells)[0], (*cells)[1]};
    data_->irradiance_planes.push_back(plane);
}

void Loader::read_scene_extras(const tinygltf::Scene& scene, int scene_index) {
    ExtrasReader extras(path_, "scenes[" + std::to_string(scene_index) + "].extras", scene.extras);
    data_->defaults.spp = extras.get_int("spp", 1, kMaxSpp);
    data_->defaults.max_depth = extras.get_int("max_depth", 0, kMaxDepth);
    if (auto res = extras.get_int_array("resolution", 2, 1, kMaxResolution)) {
        data_->defaults.width = (*res)[0];
        data_->defaults.height = (*res)[1];
    }
    if (auto bg = extras.get_vec3("background", 0.0, 1e30))
        data_->background = *bg;
    const auto units = extras.get_choice("light_units", {"photometric", "radiometric"});
    if (units.value_or("photometric") == "radiometric")
        light_unit_scale_ = 1.0;
    read_diffraction_parameters(extras);
    if (const tinygltf::Value* planes = extras.get_object_array("irradiance_planes"))
        for (std::size_t i = 0; i < planes->ArrayLen(); ++i)
            read_irradiance_plane(ExtrasReader::nested(path_,
                                                       extras.element_path("irradiance_planes", i),
                                                       planes->Get(static_cast<int>(i))));
    extras.reject_unknown_keys();
}

std::unique_ptr<detail::SceneData> Loader::load() {
    data_ = std::make_unique<detail::SceneData>();
    parse();
    data_->input_files.push_back(fs::absolute(path_).lexically_normal().string());
    const fs::path dir = fs::path(path_).parent_path();
    for (const auto& b : model_.buffers)
        if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0)
            data_->input_files.push_back(fs::absolute(dir / b.uri).lexically_normal().string());
    check_extensions();
    read_materials();

    if (model_.scenes.empty())
        fail("scenes", "the file has no scene");
    if (model_.defaultScene < -1)
        fail("scene", "negative scene index " + std::to_string(model_.defaultScene));
    const int scene_index = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (static_cast<std::size_t>(scene_index) >= model_.scenes.size())
        fail("scene", "default scene index out of range");
    const tinygltf::Scene& scene = model_.scenes[static_cast<std::size_t>(scene_index)];
    read_scene_extras(scene, scene_index);
    for (int root : scene.nodes)
        visit_node(root, dmat4(1.0), 0);

    if (data_->meshes.empty())
        fail("scenes[" + std::to_string(scene_index) + "]",
             "the scene holds no triangles (empty scene)");
    if (data_->summary.degenerate_skipped > 0)
        warn("skipped " + std::to_string(data_->summary.degenerate_skipped) +
             " zero-area triangle(s)");
    detail::finalize(*data_);
    if (data_->cameras.empty())
        warn("no camera in the scene; using a default camera framing it");
    if (data_->lights.empty())
        warn("no lights and no emissive materials: the image will be black");
    return std::move(data_);
}

}  // namespace

std::shared_ptr<Scene> load_scene(const std::string& path) {
    try {
        return std::make_shared<Scene>(Loader(path).load());
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw_input_error(
            path, "", "out of memory while loading (a count or size in the file is too large?)");
    } catch (const std::exception& e) {
        throw_input_error(path, "", e.what());
    }
}

}  // namespace fsdiff
