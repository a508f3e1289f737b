#include "render/irradiance_plane.h"

#include <cmath>

#include "core/frame.h"
#include "core/warp.h"
#include "render/diffraction_vertex.h"
#include "render/direct_light.h"
#include "render/edge_connection.h"

namespace fsdiff {

IrradiancePlane::IrradiancePlane(const IrradiancePlaneDesc& desc)
    : center_(desc.center[0], desc.center[1], desc.center[2]),
      normal_(glm::normalize(glm::dvec3(desc.normal[0], desc.normal[1], desc.normal[2]))),
      up_(desc.up[0], desc.up[1], desc.up[2]),
      size_(desc.size[0], desc.size[1]),
      cells_(desc.cells[0], desc.cells[1]),
      hemisphere_(desc.hemisphere),
      light_tracing_(desc.light_tracing) {
    up_ = glm::normalize(up_ - glm::dot(up_, normal_) * normal_);
    right_ = glm::cross(up_, normal_);
}

vec3 IrradiancePlane::point(vec2 r) const {
    const double sx = static_cast<double>(r.x) / cells_.x - 0.5;
    const double sy = 0.5 - static_cast<double>(r.y) / cells_.y;
    return vec3(center_ + sx * size_.x * right_ + sy * size_.y * up_);
}

namespace {

// The edge connections of the cell a thread is sampling: prepared at the
// cell's centre on its first sample, reused for the cell's next ones (the
// scheduler draws a pixel's samples in a row on one thread).
struct ConnectionCache {
    std::uint64_t render_id = 0;
    const IrradiancePlane* plane = nullptr;
    glm::ivec2 cell{-1};
    EdgeConnection connection;
};

EdgeConnection* connections_for(const detail::SceneData& scene, const IntegratorSettings& settings,
                                const IrradiancePlane& plane, vec2 r, RayCounters& counters) {
    if (!connections_enabled(scene, settings))
        return nullptr;
    thread_local ConnectionCache cache;
    const glm::ivec2 cell(static_cast<int>(std::floor(r.x)), static_cast<int>(std::floor(r.y)));
    if (cache.render_id != settings.render_id || cache.plane != &plane || cache.cell != cell) {
        const ConnectionBeam beam = connection_beam(settings);
        const bool pairs = settings.connection_order >= 2;
        cache.connection.prepare(scene, beam, plane.point(vec2(cell) + 0.5f), counters, true,
                                 pairs);
        // A cell whose centre lies inside a solid (a cell straddling a
        // wall) would get no entries, though its samples outside it are
        // shadowed cells like any: where the centre has no entry and lies
        // inside a solid, the cell's quarter points are tried in turn.
        const bool inside = cache.connection.inside();
        for (int q = 0;
             q < 4 && inside && cache.connection.empty() && !cache.connection.sees_a_light(); ++q)
            cache.connection.prepare(
                scene, beam,
                plane.point(vec2(cell) + vec2(0.25f + 0.5f * (q & 1), 0.25f + 0.5f * (q >> 1))),
                counters, true, pairs);
        cache.render_id = settings.render_id;
        cache.plane = &plane;
        cache.cell = cell;
    }
    return &cache.connection;
}

}  // namespace

Spectrum IrradiancePlane::sample(const detail::SceneData& scene, const IntegratorSettings& settings,
                                 const PixelSample& sample, Rng& rng, RayCounters& counters,
                                 DiffractionCounters* dc) const {
    const vec2 r = sample.raster;
    const vec3 x = point(r);
    const vec3 n(normal_);
    const bool hemisphere = hemisphere_;
    EdgeConnection* connection = connections_for(scene, settings, *this, r, counters);
    if (connection && !connection->empty())
        connection->set_point(scene, x);
    const bool only_connections = connection && settings.connections == Connections::Only;
    // The sensor's own directional density and "response" (the integrand's
    // weight: cos(theta) on the front hemisphere, or 1 on the sphere).
    const auto pdf_of = [&](const vec3& w) {
        if (!hemisphere)
            return 1.0f / (4.0f * kPi);
        return std::max(0.0f, glm::dot(w, n)) / kPi;
    };
    const auto response = [&](const vec3& w) {
        return hemisphere ? std::max(0.0f, glm::dot(w, n)) : 1.0f;
    };
    Spectrum e_light(0.0f);
    if (settings.strategy != Strategy::BsdfOnly && !scene.light_sampler.empty()) {
        const auto respond = [&](const vec3& wi) {
            const float c = response(wi);
            if (!(c > 0.0f))
                return VertexResponse{};
            // Alone with connections (which leave one-segment paths to it),
            // light sampling has weight 1.
            return VertexResponse{Spectrum(c), only_connections ? 0.0f : pdf_of(wi)};
        };
        e_light = sample_direct_light(
            scene, settings.strategy, x, [&](const vec3&) { return x; }, respond, rng, counters);
    }
    add_finite_mean(counters.carried_cell_light, e_light);

    // The cell's own direction; with connections, its paths of two or more
    // segments share the power heuristic with theirs.
    const vec2 u(rng.uniform(), rng.uniform());
    vec3 w;
    float weight;  // response / density
    if (hemisphere) {
        w = Frame(n).to_world(square_to_cosine_hemisphere(u));
        weight = kPi;
    } else {
        w = square_to_uniform_sphere(u);
        weight = 4.0f * kPi;
    }
    const EdgeConnection* relays = connection && connection->has_pairs() ? connection : nullptr;
    PathStart start;
    start.specular = false;
    start.pdf = pdf_of(w);
    start.relays = relays;
    w = glm::normalize(w);
    Spectrum e_paths(0.0f);
    if (start.pdf > 0.0f && !only_connections) {
        if (connection && !connection->empty())
            start.continuation_weight = power_heuristic(start.pdf, connection->pdf(w));
        e_paths = weight * trace_path(scene, settings, x, w, rng, counters, dc, start);
    }
    add_finite_mean(counters.carried_paths, e_paths);

    Spectrum e_connection(0.0f);
    if (connection && !connection->empty()) {
        const glm::dvec3& uc = sample.choice;  // (stratified over the cell)
        vec3 wc;
        float pdf_c = 0.0f;
        const float c = connection->sample(uc.x, {uc.y, uc.z}, wc, pdf_c) ? response(wc) : 0.0f;
        if (c > 0.0f) {
            PathStart cs;
            cs.specular = false;
            cs.first_emission = false;
            cs.continuation_weight = only_connections ? 1.0f : power_heuristic(pdf_c, pdf_of(wc));
            cs.relays = relays;
            cs.relay_choice = relays ? &sample.relay : nullptr;  // (stratified over the cell)
            e_connection = (c / pdf_c) * trace_path(scene, settings, x, wc, rng, counters, dc, cs);
        }
    }
    add_finite_mean(counters.carried_connections, e_connection);
    return e_light + e_paths + e_connection;
}

bool IrradiancePlane::crossing(const vec3& o, const vec3& d, float t_max, std::size_t& cell,
                               double& factor) const {
    const glm::dvec3 od(o), dd(d);
    const double cos_n = glm::dot(dd, normal_);
    if (cos_n == 0.0 || (hemisphere_ && !(cos_n < 0.0)))
        return false;  // parallel, or arriving from behind in planar mode
    const double t = glm::dot(center_ - od, normal_) / cos_n;
    if (!(t > 0.0 && t < static_cast<double>(t_max)))
        return false;
    const glm::dvec3 q = od + t * dd - center_;
    const double sx = glm::dot(q, right_) / size_.x + 0.5;  // [0, 1) across the columns
    const double sy = 0.5 - glm::dot(q, up_) / size_.y;     // [0, 1) down the rows
    if (!(sx >= 0.0 && sx < 1.0 && sy >= 0.0 && sy < 1.0))
        return false;
    const auto col =
        std::min(static_cast<std::size_t>(sx * cells_.x), static_cast<std::size_t>(cells_.x - 1));
    const auto row =
        std::min(static_cast<std::size_t>(sy * cells_.y), static_cast<std::size_t>(cells_.y - 1));
    cell = row * static_cast<std::size_t>(cells_.x) + col;
    const double area = size_.x * size_.y / (static_cast<double>(cells_.x) * cells_.y);
    factor = hemisphere_ ? 1.0 / area : 1.0 / (area * std::abs(cos_n));
    return true;
}

}  // namespace fsdiff
