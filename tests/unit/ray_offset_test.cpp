// Spawned rays never re-hit the triangle they leave, at any scale of
// coordinates: checked with Embree itself on a closed convex mesh, where a
// ray leaving outwards must hit nothing at all and a ray leaving inwards
// must hit a different triangle.
#include <catch2/catch.hpp>

#include "core/rng.h"
#include "core/warp.h"
#include "geometry/embree_scene.h"
#include "geometry/ray_offset.h"

using namespace fsdiff;

namespace {

Mesh uv_sphere(const dvec3& center, double radius, int rings, int segments) {
    Mesh m;
    m.name = "sphere";
    for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j < segments; ++j) {
            const double phi = 2.0 * M_PI * j / segments;
            const dvec3 p =
                center + radius * dvec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                        std::sin(theta) * std::sin(phi));
            m.positions.push_back(vec3(p));
        }
    }
    auto idx = [&](int i, int j) { return static_cast<unsigned>(i * segments + (j % segments)); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const glm::uvec3 a(idx(i, j), idx(i, j + 1), idx(i + 1, j + 1));
            const glm::uvec3 b(idx(i, j), idx(i + 1, j + 1), idx(i + 1, j));
            for (const glm::uvec3& t : {a, b}) {
                m.triangles.push_back(t);
                if (!(glm::length(m.area_normal(m.triangles.size() - 1)) > 0.0f))
                    m.triangles.pop_back();
            }
        }
    // Outward orientation: flip every triangle whose normal points to the centre.
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const vec3 c = (m.positions[m.triangles[t].x] + m.positions[m.triangles[t].y] +
                        m.positions[m.triangles[t].z]) /
                       3.0f;
        if (glm::dot(m.area_normal(t), c - vec3(center)) < 0.0f)
            std::swap(m.triangles[t].y, m.triangles[t].z);
    }
    return m;
}

struct Failures {
    int outward_hits = 0, self_hits = 0, inward_misses = 0, any_hits = 0, rays = 0;
};

Failures shoot_from_surface(const Mesh& mesh, int count, std::uint64_t seed) {
    EmbreeScene bvh;
    bvh.build({mesh});
    Rng rng(seed, 0);
    Failures f;
    for (int k = 0; k < count; ++k) {
        const auto tri =
            static_cast<std::size_t>(rng.uniform() * static_cast<float>(mesh.triangles.size())) %
            mesh.triangles.size();
        const glm::uvec3 t = mesh.triangles[tri];
        const vec2 b = square_to_triangle(vec2(rng.uniform(), rng.uniform()));
        const SurfacePoint sp =
            surface_point(mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z], b.x, b.y);
        const vec3 n = glm::normalize(mesh.area_normal(tri));
        // Half the rays nearly tangent to the surface: the hard case.
        vec3 w = square_to_uniform_sphere(vec2(rng.uniform(), rng.uniform()));
        if (k % 2 == 0)
            w = glm::normalize(w - n * (0.999f * glm::dot(w, n)));
        const bool outward = glm::dot(w, n) > 0.0f;
        const RayHit hit = bvh.intersect(offset_ray_origin(sp, n, w), w);
        ++f.rays;
        if (hit.valid())
            ++f.any_hits;
        if (outward && hit.valid())
            ++f.outward_hits;
        if (hit.valid() && hit.triangle == tri)
            ++f.self_hits;
        if (!outward && !hit.valid())
            ++f.inward_misses;
    }
    return f;
}

}  // namespace

TEST_CASE("ray offset: no self-intersection at any scale", "[geometry]") {
    struct Case {
        const char* name;
        dvec3 center;
        double radius;
    };
    const Case cases[] = {
        {"1e-3 m from the origin, radius 1e-4 m", dvec3(6e-4, 8e-4, 0.0), 1e-4},
        {"at the origin, radius 1 m", dvec3(0.0), 1.0},
        {"1e5 m from the origin, radius 10 m", dvec3(1e5, 2e4, -3e4), 10.0},
        {"1e5 m from the origin, radius 1e3 m", dvec3(-6e4, 8e4, 0.0), 1e3},
    };
    for (const Case& c : cases) {
        SECTION(c.name) {
            const Mesh sphere = uv_sphere(c.center, c.radius, 24, 48);
            const Failures f = shoot_from_surface(sphere, 40000, 17);
            INFO(c.name << ": " << f.rays << " rays");
            CHECK(f.outward_hits == 0);
            CHECK(f.self_hits == 0);
            CHECK(f.inward_misses == 0);
        }
    }
}

TEST_CASE("ray offset: a plane at exactly y = 0 (zero error in y) is left cleanly", "[geometry]") {
    Mesh floor;
    floor.name = "floor";
    floor.positions = {{-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f}, {0.5f, 0, -0.5f}, {-0.5f, 0, -0.5f}};
    floor.triangles = {{0, 1, 2}, {0, 2, 3}};
    const Failures f = shoot_from_surface(floor, 40000, 23);
    // A single plane: no ray leaving it, up or down, may hit it.
    CHECK(f.any_hits == 0);
}
