// Closed parts of a mesh turned outward at load (geometry/orientation.h).
#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

#include "geometry/orientation.h"

using namespace fsdiff;

namespace {

// An axis-aligned box of 12 triangles with 24 unwelded vertices (each face
// its own four, as exporters write them), wound outward.
void add_box(Mesh& m, const vec3& lo, const vec3& hi) {
    const vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z},
                       {lo.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z},
                       {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 4, 7, 3},
                             {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}};
    for (const auto& q : quads) {
        const auto base = static_cast<unsigned>(m.positions.size());
        for (int k = 0; k < 4; ++k)
            m.positions.push_back(c[q[k]]);
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
    }
}

// Every triangle's normal points away from `centre`.
bool outward(const Mesh& m, std::size_t first, std::size_t count, const vec3& centre) {
    for (std::size_t t = first; t < first + count; ++t) {
        const vec3 p = m.positions[m.triangles[t].x];
        if (!(glm::dot(m.area_normal(t), p - centre) > 0.0f))
            return false;
    }
    return true;
}

void reverse(Mesh& m, std::size_t t) {
    std::swap(m.triangles[t].y, m.triangles[t].z);
}

}  // namespace

TEST_CASE("orientation: closed parts end up wound outward, open ones as they were", "[unit]") {
    SECTION("an outward box is left alone") {
        Mesh m;
        add_box(m, vec3(0), vec3(1, 2, 3));
        const OrientationFix fix = orient_closed_parts(m);
        CHECK(fix.closed_parts == 1);
        CHECK(fix.turned_parts == 0);
        CHECK(outward(m, 0, 12, vec3(0.5f, 1, 1.5f)));
    }
    SECTION("an inward box is turned, every triangle") {
        Mesh m;
        add_box(m, vec3(0), vec3(1, 2, 3));
        for (std::size_t t = 0; t < 12; ++t)
            reverse(m, t);
        const OrientationFix fix = orient_closed_parts(m);
        CHECK(fix.turned_parts == 1);
        CHECK(fix.turned_triangles == 12);
        CHECK(outward(m, 0, 12, vec3(0.5f, 1, 1.5f)));
    }
    SECTION("inconsistent winding is made consistent, then outward") {
        Mesh m;
        add_box(m, vec3(-5), vec3(-4));
        for (const std::size_t t : {1u, 4u, 7u})
            reverse(m, t);
        const OrientationFix fix = orient_closed_parts(m);
        CHECK(fix.turned_triangles == 3);
        CHECK(outward(m, 0, 12, vec3(-4.5f)));
        // The majority does not decide: nine of twelve reversed end outward too.
        Mesh n;
        add_box(n, vec3(-5), vec3(-4));
        for (std::size_t t = 0; t < 9; ++t)
            reverse(n, t);
        orient_closed_parts(n);
        CHECK(outward(n, 0, 12, vec3(-4.5f)));
    }
    SECTION("two solids in one mesh, one inward: only that one is turned") {
        Mesh m;
        add_box(m, vec3(0), vec3(1));
        add_box(m, vec3(3), vec3(4));
        for (std::size_t t = 12; t < 24; ++t)
            reverse(m, t);
        const OrientationFix fix = orient_closed_parts(m);
        CHECK(fix.closed_parts == 2);
        CHECK(fix.turned_parts == 1);
        CHECK(outward(m, 0, 12, vec3(0.5f)));
        CHECK(outward(m, 12, 12, vec3(3.5f)));
    }
    SECTION("an open box (one face missing) and a lone quad are left as they were") {
        Mesh m;
        add_box(m, vec3(0), vec3(1));
        m.triangles.erase(m.triangles.begin() + 10, m.triangles.begin() + 12);
        for (std::size_t t = 0; t < 10; ++t)
            reverse(m, t);
        const auto before = m.triangles;
        const OrientationFix fix = orient_closed_parts(m);
        CHECK(fix.closed_parts == 0);
        CHECK(m.triangles == before);
    }
}
