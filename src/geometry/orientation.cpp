#include "geometry/orientation.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <utility>
#include <vector>

namespace fsdiff {

namespace {

// One id per distinct position (bitwise equality of the three floats).
std::vector<std::uint32_t> weld(const Mesh& mesh) {
    struct Key {
        std::uint32_t x, y, z;
        bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            return (static_cast<std::size_t>(k.x) * 73856093u) ^
                   (static_cast<std::size_t>(k.y) * 19349663u) ^
                   (static_cast<std::size_t>(k.z) * 83492791u);
        }
    };
    std::unordered_map<Key, std::uint32_t, Hash> ids;
    std::vector<std::uint32_t> out(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        Key k{};
        std::memcpy(&k.x, &mesh.positions[i].x, 4);
        std::memcpy(&k.y, &mesh.positions[i].y, 4);
        std::memcpy(&k.z, &mesh.positions[i].z, 4);
        out[i] = ids.emplace(k, static_cast<std::uint32_t>(ids.size())).first->second;
    }
    return out;
}

struct Use {
    std::uint32_t triangle;
    bool forward;  // traverses the edge from its lower welded id to its higher
};

}  // namespace

OrientationFix orient_closed_parts(Mesh& mesh) {
    OrientationFix fix;
    const std::vector<std::uint32_t> id = weld(mesh);
    const std::size_t n = mesh.triangles.size();
    // Each triangle's three edges (welded ids), and who uses each edge.
    std::vector<std::array<std::uint64_t, 3>> edge_of(n);
    std::unordered_map<std::uint64_t, std::vector<Use>> uses;
    std::vector<bool> degenerate(n, false);
    for (std::size_t t = 0; t < n; ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const std::uint32_t v[3] = {id[tri.x], id[tri.y], id[tri.z]};
        degenerate[t] = v[0] == v[1] || v[1] == v[2] || v[2] == v[0];
        for (int i = 0; i < 3 && !degenerate[t]; ++i) {
            const std::uint32_t a = v[i], b = v[(i + 1) % 3];
            const std::uint64_t key =
                (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
            edge_of[t][static_cast<std::size_t>(i)] = key;
            uses[key].push_back({static_cast<std::uint32_t>(t), a < b});
        }
    }
    // Parts: triangles joined across edges that exactly two of them use.
    // turn[t]: t's winding is reversed relative to the part's first one.
    std::vector<int> part(n, -1);
    std::vector<bool> turn(n, false);
    std::vector<std::uint32_t> members, queue;
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (part[seed] >= 0 || degenerate[seed])
            continue;
        const int label = static_cast<int>(seed);
        members.clear();
        queue.assign(1, static_cast<std::uint32_t>(seed));
        part[seed] = label;
        bool closed = true, orientable = true;
        while (!queue.empty()) {
            const std::uint32_t t = queue.back();
            queue.pop_back();
            members.push_back(t);
            for (const std::uint64_t key : edge_of[t]) {
                const std::vector<Use>& u = uses[key];
                if (u.size() != 2) {
                    closed = false;  // a boundary or a non-manifold edge
                    continue;
                }
                const Use& self = u[0].triangle == t ? u[0] : u[1];
                const Use& other = u[0].triangle == t ? u[1] : u[0];
                // Consistent neighbours traverse the edge in opposite directions.
                const bool other_turn = turn[t] != (self.forward == other.forward);
                if (part[other.triangle] < 0) {
                    part[other.triangle] = label;
                    turn[other.triangle] = other_turn;
                    queue.push_back(other.triangle);
                } else if (turn[other.triangle] != other_turn) {
                    orientable = false;  // a Moebius strip, a Klein bottle
                }
            }
        }
        if (!closed || !orientable)
            continue;
        ++fix.closed_parts;
        // Signed volume (x 6) as wound after the turns: outward when positive.
        double volume = 0.0;
        for (const std::uint32_t t : members) {
            const glm::uvec3 tri = mesh.triangles[t];
            const glm::dvec3 a(mesh.positions[tri.x]), b(mesh.positions[tri.y]),
                c(mesh.positions[tri.z]);
            const double v = glm::dot(a, glm::cross(b, c));
            volume += turn[t] ? -v : v;
        }
        const bool inward = volume < 0.0;
        std::size_t turned = 0;
        for (const std::uint32_t t : members)
            if (turn[t] != inward) {
                std::swap(mesh.triangles[t].y, mesh.triangles[t].z);
                ++turned;
            }
        if (turned > 0) {
            ++fix.turned_parts;
            fix.turned_triangles += turned;
        }
    }
    return fix;
}

}  // namespace fsdiff
