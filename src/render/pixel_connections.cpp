#include "render/pixel_connections.h"

#include <cmath>
#include <limits>

#include "geometry/ray_offset.h"
#include "render/interaction.h"

namespace fsdiff {

namespace {

// Whether p lies on the plane through q with unit normal n (the same face
// or a coplanar one): within 1 mm, or 1e-5 of the distance from the
// origin at large coordinates.
bool on_plane(const vec3& p, const vec3& q, const vec3& n) {
    const float tolerance = 1e-3f + 1e-5f * std::max(glm::length(q), glm::length(p));
    return std::abs(glm::dot(p - q, n)) <= tolerance;
}

bool same_plane(const vec3& p, const vec3& ng, const vec3& q, const vec3& nq) {
    return glm::dot(ng, nq) > 0.999f && on_plane(p, q, nq);
}

}  // namespace

void PixelConnections::prepare(const detail::SceneData& scene, const IntegratorSettings& settings,
                               const Camera& camera, glm::ivec2 pixel, RayCounters& counters) {
    const auto offset = [](int i) {
        if (i == 0)
            return vec2(0.5f);
        const int k = i - 1;
        return (vec2(static_cast<float>(k % kGrid), static_cast<float>(k / kGrid)) + 0.5f) /
               static_cast<float>(kGrid);
    };
    int prepared = 0;
    for (int i = 0; i < kProbes; ++i) {
        Probe& probe = probes_[static_cast<std::size_t>(i)];
        probe = Probe{};
        const CameraRay ray = camera.generate(vec2(pixel) + offset(i));
        ++counters.camera;
        const RayHit hit = scene.bvh.intersect(ray.o, ray.d);
        if (!hit.valid())
            continue;
        const Interaction it = make_interaction(scene, hit);
        probe.hit = true;
        probe.p = it.sp.p;
        probe.ng = it.ng;
        bool shared = false;
        for (int j = 0; j < i && !shared; ++j) {
            const Probe& earlier = probes_[static_cast<std::size_t>(j)];
            if (earlier.hit && same_plane(probe.p, probe.ng, earlier.p, earlier.ng)) {
                probe.connection = earlier.connection;
                shared = true;
            }
        }
        if (shared || it.material->bsdf->is_delta())
            continue;
        EdgeConnection& c = connections_[static_cast<std::size_t>(prepared)];
        // Just off the surface, on the camera's side.
        c.prepare(scene, connection_beam(settings), offset_ray_origin(it.sp, it.ng, -ray.d),
                  counters, true, settings.connection_order >= 2);
        if (!c.empty())
            probe.connection = prepared++;
    }
}

bool PixelConnections::usable() const {
    for (const Probe& probe : probes_)
        if (probe.connection >= 0)
            return true;
    return false;
}

EdgeConnection* PixelConnections::at(const vec3& p, const vec3& ng) {
    const Probe* nearest = nullptr;
    float best = std::numeric_limits<float>::infinity();
    for (const Probe& probe : probes_) {
        if (!probe.hit)
            continue;
        if (same_plane(p, ng, probe.p, probe.ng)) {
            nearest = &probe;
            break;
        }
        const float d = glm::length(p - probe.p);
        if (d < best) {
            best = d;
            nearest = &probe;
        }
    }
    if (!nearest || nearest->connection < 0)
        return nullptr;
    return &connections_[static_cast<std::size_t>(nearest->connection)];
}

}  // namespace fsdiff
