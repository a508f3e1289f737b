#include "tests/support/scene_builder.h"

namespace fsdiff::test {

SceneBuilder::SceneBuilder() : data_(std::make_unique<detail::SceneData>()) {}

int SceneBuilder::material(std::unique_ptr<Bsdf> bsdf, const Spectrum& emission,
                           bool double_sided) {
    detail::Material m;
    m.name = "material" + std::to_string(data_->materials.size());
    m.bsdf = std::move(bsdf);
    m.emission = emission;
    m.double_sided = double_sided;
    data_->materials.push_back(std::move(m));
    return static_cast<int>(data_->materials.size() - 1);
}

void SceneBuilder::quad(const vec3& corner, const vec3& u, const vec3& v, int material) {
    Mesh mesh;
    mesh.name = "quad" + std::to_string(data_->meshes.size());
    mesh.positions = {corner, corner + u, corner + u + v, corner + v};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh.material = material;
    data_->meshes.push_back(std::move(mesh));
}

void SceneBuilder::box_inward(const vec3& lo, const vec3& hi, int material) {
    const vec3 d = hi - lo;
    const vec3 x(d.x, 0, 0), y(0, d.y, 0), z(0, 0, d.z);
    quad(lo, z, x, material);      // floor (y = lo), normal +y
    quad(lo + y, x, z, material);  // ceiling, normal -y
    quad(lo, x, y, material);      // back (z = lo), normal +z
    quad(lo + z, y, x, material);  // front, normal -z
    quad(lo, y, z, material);      // left (x = lo), normal +x
    quad(lo + x, z, y, material);  // right, normal -x
}

void SceneBuilder::sphere_inward(const vec3& center, float radius, int rings, int material) {
    Mesh mesh;
    mesh.name = "sphere" + std::to_string(data_->meshes.size());
    const int segments = 2 * rings;
    // Vertex 0 the south pole, then rings - 1 latitude circles of
    // `segments` vertices, then the north pole.
    mesh.positions.push_back(center - vec3(0, radius, 0));
    for (int i = 1; i < rings; ++i) {
        const float theta = kPi * static_cast<float>(i) / static_cast<float>(rings);
        for (int j = 0; j < segments; ++j) {
            const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(segments);
            mesh.positions.push_back(center + radius * vec3(std::sin(theta) * std::cos(phi),
                                                            -std::cos(theta),
                                                            std::sin(theta) * std::sin(phi)));
        }
    }
    const auto north = static_cast<unsigned>(mesh.positions.size());
    mesh.positions.push_back(center + vec3(0, radius, 0));
    const auto at = [&](int i, int j) {  // circle i (1 .. rings - 1), segment j
        return static_cast<unsigned>(1 + (i - 1) * segments + (j % segments));
    };
    // Wound so that (b - a) x (c - a) points to the centre.
    for (int j = 0; j < segments; ++j) {
        mesh.triangles.emplace_back(0u, at(1, j + 1), at(1, j));
        mesh.triangles.emplace_back(north, at(rings - 1, j), at(rings - 1, j + 1));
        for (int i = 1; i + 1 < rings; ++i) {
            mesh.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
            mesh.triangles.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
        }
    }
    mesh.material = material;
    data_->meshes.push_back(std::move(mesh));
}

void SceneBuilder::box_solid(const vec3& lo, const vec3& hi, int material) {
    Mesh mesh;
    mesh.name = "box" + std::to_string(data_->meshes.size());
    for (int i = 0; i < 8; ++i)  // vertex i: bit 0 -> x, bit 1 -> y, bit 2 -> z at hi
        mesh.positions.emplace_back((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y,
                                    (i & 4) ? hi.z : lo.z);
    // Each face's corners counter-clockwise seen from outside.
    const unsigned faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : faces) {
        mesh.triangles.emplace_back(f[0], f[1], f[2]);
        mesh.triangles.emplace_back(f[0], f[2], f[3]);
    }
    mesh.material = material;
    data_->meshes.push_back(std::move(mesh));
}

void SceneBuilder::slab_solid(const std::vector<float>& xs, const std::vector<float>& ys, float z0,
                              float z1, int material) {
    Mesh mesh;
    mesh.name = "slab" + std::to_string(data_->meshes.size());
    const auto nx = static_cast<unsigned>(xs.size()), ny = static_cast<unsigned>(ys.size());
    // Vertex (i, j, layer): layer 0 at z0, 1 at z1; the border of both
    // layers is shared by the sides, so the mesh is closed once welded.
    const auto vertex = [&](unsigned i, unsigned j, unsigned layer) {
        return (layer * ny + j) * nx + i;
    };
    for (unsigned layer = 0; layer < 2; ++layer)
        for (unsigned j = 0; j < ny; ++j)
            for (unsigned i = 0; i < nx; ++i)
                mesh.positions.emplace_back(xs[i], ys[j], layer == 0 ? z0 : z1);
    const auto quad = [&](unsigned a, unsigned b, unsigned c, unsigned d) {  // CCW from outside
        mesh.triangles.emplace_back(a, b, c);
        mesh.triangles.emplace_back(a, c, d);
    };
    for (unsigned j = 0; j + 1 < ny; ++j)
        for (unsigned i = 0; i + 1 < nx; ++i) {
            // z0 face, normal -z; z1 face, normal +z.
            quad(vertex(i, j, 0), vertex(i, j + 1, 0), vertex(i + 1, j + 1, 0),
                 vertex(i + 1, j, 0));
            quad(vertex(i, j, 1), vertex(i + 1, j, 1), vertex(i + 1, j + 1, 1),
                 vertex(i, j + 1, 1));
        }
    for (unsigned i = 0; i + 1 < nx; ++i) {
        quad(vertex(i, 0, 0), vertex(i + 1, 0, 0), vertex(i + 1, 0, 1), vertex(i, 0, 1));  // -y
        quad(vertex(i, ny - 1, 0), vertex(i, ny - 1, 1), vertex(i + 1, ny - 1, 1),
             vertex(i + 1, ny - 1, 0));  // +y
    }
    for (unsigned j = 0; j + 1 < ny; ++j) {
        quad(vertex(0, j, 0), vertex(0, j, 1), vertex(0, j + 1, 1), vertex(0, j + 1, 0));  // -x
        quad(vertex(nx - 1, j, 0), vertex(nx - 1, j + 1, 0), vertex(nx - 1, j + 1, 1),
             vertex(nx - 1, j, 1));  // +x
    }
    mesh.material = material;
    data_->meshes.push_back(std::move(mesh));
}

IrradiancePlaneDesc& SceneBuilder::irradiance_plane(const std::string& name,
                                                    const glm::dvec3& center,
                                                    const glm::dvec3& normal, const glm::dvec3& up,
                                                    glm::dvec2 size, glm::ivec2 cells) {
    IrradiancePlaneDesc plane;
    plane.name = name;
    plane.center = {center.x, center.y, center.z};
    plane.normal = {normal.x, normal.y, normal.z};
    plane.up = {up.x, up.y, up.z};
    plane.size = {size.x, size.y};
    plane.cells = {cells.x, cells.y};
    data_->irradiance_planes.push_back(plane);
    return data_->irradiance_planes.back();
}

void SceneBuilder::set_diffraction(int material, bool on) {
    data_->materials.at(static_cast<std::size_t>(material)).diffraction = on;
}

void SceneBuilder::point_light(const vec3& position, const Spectrum& intensity) {
    data_->lights.push_back(make_point_light(position, intensity));
    ++data_->summary.point_lights;
}

mat4 look_along(const vec3& eye, const vec3& forward, const vec3& up) {
    const vec3 f = glm::normalize(forward);
    const vec3 r = glm::normalize(glm::cross(f, up));
    const vec3 u = glm::cross(r, f);
    mat4 m(1.0f);
    m[0] = vec4(r, 0);
    m[1] = vec4(u, 0);
    m[2] = vec4(-f, 0);
    m[3] = vec4(eye, 1);
    return m;
}

void SceneBuilder::orthographic_camera(const vec3& eye, const vec3& forward, const vec3& up,
                                       float ymag) {
    CameraDesc c;
    c.name = "ortho" + std::to_string(data_->cameras.size());
    c.orthographic = true;
    c.ymag = ymag;
    c.xmag = ymag;
    c.to_world = look_along(eye, forward, up);
    data_->cameras.push_back(c);
}

void SceneBuilder::perspective_camera(const vec3& eye, const vec3& forward, const vec3& up,
                                      float yfov) {
    CameraDesc c;
    c.name = "persp" + std::to_string(data_->cameras.size());
    c.yfov = yfov;
    c.aspect = 1.0f;
    c.to_world = look_along(eye, forward, up);
    data_->cameras.push_back(c);
}

std::shared_ptr<Scene> SceneBuilder::build() {
    detail::finalize(*data_);
    auto scene = std::make_shared<Scene>(std::move(data_));
    data_ = std::make_unique<detail::SceneData>();
    return scene;
}

}  // namespace fsdiff::test
