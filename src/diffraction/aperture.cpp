#include "diffraction/aperture.h"

#include <cmath>
#include <map>

#include "diffraction/beam_moments.h"

namespace fsdiff::diffraction {

namespace {

// Edges and the beam's integrals reach one sigma past the footprint radius,
// within the triangles the footprint holds. An edge that crosses the
// footprint would otherwise end where the beam's amplitude is still
// exp(-R_f^2 / (4 sigma^2)) (0.1 of its peak at R_f = 3 sigma), and that end
// radiates: on a slit the lobe's error against the exact integral is 6.4 %
// with edges cut at R_f = 3 sigma and 2.4 % with the margin, the same as
// at R_f = 4 sigma (lobe_accuracy_test). At R_f + sigma the amplitude is
// 0.018 of its peak. A tessellated edge ends at the last triangle the
// footprint query returned, between R_f and R_f + sigma.
constexpr double kEdgeMarginSigmas = 1.0;

// A front face: local 3D vertices (relative to p), the depth gradient of its
// face and, per edge i (v[i] -> v[i+1]), whether it lies on an edge that
// carries a wave (a silhouette, or a crease between front faces of
// different slope) and the mask length of that whole geometric edge
// (chain_mask_lengths).
struct Piece {
    std::array<glm::dvec3, 3> v;
    std::array<bool, 3> silhouette;
    std::array<bool, 3> crease;  // of those, the ones between two front faces
    std::array<double, 3> mask_length;
    glm::dvec2 slope{0.0};
};

struct Builder {
    const ApertureSettings& settings;
    Aperture& out;
    double radius;  // footprint radius R_f, m
    double outer;   // R_f + sigma: how far edges and integrals reach, m

    glm::dvec2 project(const glm::dvec3& x) const {
        return {glm::dot(out.t, x), glm::dot(out.b, x)};
    }
    double depth(const glm::dvec3& x) const { return glm::dot(out.d, x); }

    // The beam amplitude on the aperture plane; the depth phase enters per
    // direction, in edge_wave (edge_wave.h).
    double amplitude(glm::dvec2 q) const {
        const double s = out.sigma;
        return std::exp(-glm::dot(q, q) / (4.0 * s * s)) / std::sqrt(kTwoPiD * s * s);
    }

    // Smallest distance from the origin to the projected triangle.
    static double distance_to_origin(const std::array<glm::dvec2, 3>& u) {
        const double s =
            (u[1].x - u[0].x) * (u[2].y - u[0].y) - (u[2].x - u[0].x) * (u[1].y - u[0].y);
        bool inside = true;
        double best = 1e300;
        for (int i = 0; i < 3; ++i) {
            const glm::dvec2 a = u[i], b = u[(i + 1) % 3];
            const double side = a.x * b.y - a.y * b.x;  // (a - 0) x (b - 0)
            if (side * s < 0.0)
                inside = false;
            const glm::dvec2 ab = b - a;
            const double len2 = glm::dot(ab, ab);
            const double t = len2 > 0.0 ? std::clamp(-glm::dot(a, ab) / len2, 0.0, 1.0) : 0.0;
            best = std::min(best, glm::length(a + t * ab));
        }
        return inside ? 0.0 : best;
    }

    // One front face: its projection (for the exit-point test), its exact
    // share of P_A, psi(0) and M inside the disc of radius outer, and the wave
    // pieces of its silhouette and crease edges.
    void add(const Piece& piece) {
        ProjectedTriangle tri;
        for (int i = 0; i < 3; ++i)
            tri.u[i] = project(piece.v[i]);
        if (distance_to_origin(tri.u) > outer)
            return;  // outside the footprint and its margin
        const std::array<glm::dvec2, 3>& u = tri.u;
        const double signed_area =
            0.5 * ((u[1].x - u[0].x) * (u[2].y - u[0].y) - (u[2].x - u[0].x) * (u[1].y - u[0].y));
        tri.area = std::abs(signed_area);
        if (!(tri.area > 0.0))
            return;  // seen edge-on: covers nothing
        out.triangles.push_back(tri);
        moments.add_triangle(u);
        for (int i = 0; i < 3; ++i)
            if (piece.silhouette[i])
                add_span(piece, i, signed_area > 0.0);
    }

    // A silhouette (or crease) edge of one face, oriented with the obstacle
    // on its left, before the collinear edges of a meshed outline are joined.
    struct Span {
        glm::dvec2 a, b;  // projected ends, m
        double za, zb;    // depths at a and b, m
        glm::dvec2 slope;
        bool crease;
        double mask_length;
    };
    std::vector<Span> spans{};

    void add_span(const Piece& piece, int i, bool counter_clockwise) {
        // Counter-clockwise in (t, b) puts the outward normal (e_y, -e_x)
        // on the right of e; a clockwise face is walked backwards.
        const int from = counter_clockwise ? i : (i + 1) % 3;
        const int to = counter_clockwise ? (i + 1) % 3 : i;
        spans.push_back({project(piece.v[from]), project(piece.v[to]), depth(piece.v[from]),
                         depth(piece.v[to]), piece.slope, piece.crease[i], piece.mask_length[i]});
    }

    // Joins spans that continue one another (the end of one is bitwise the
    // start of the next: the same mesh vertex) along one line, on faces of
    // the same slope, with the same crease flag and mask: a meshed outline
    // becomes its geometric edges, each then cut into pieces as a whole
    // rather than mesh edge by mesh edge (a 32 x 32 plate: 109 pieces -> 16).
    void add_edges() {
        const auto key = [](glm::dvec2 q) { return std::make_pair(q.x, q.y); };
        std::map<std::pair<double, double>, std::size_t> starting;
        for (std::size_t i = 0; i < spans.size(); ++i)
            starting.emplace(key(spans[i].a), i);
        const auto continues = [&](const Span& s, const Span& t) {
            const glm::dvec2 u = s.b - s.a, v = t.b - t.a;
            const double cross = u.x * v.y - u.y * v.x;
            return glm::dot(u, v) > 0.0 &&
                   std::abs(cross) <= 1e-9 * glm::length(u) * glm::length(v) &&
                   glm::length(s.slope - t.slope) <= 1e-9 && s.crease == t.crease &&
                   s.mask_length == t.mask_length;
        };
        // next[i]: the span continuing span i, if any; has_previous marks chain interiors.
        std::vector<std::size_t> next(spans.size(), spans.size());
        std::vector<bool> has_previous(spans.size(), false);
        for (std::size_t i = 0; i < spans.size(); ++i) {
            const auto it = starting.find(key(spans[i].b));
            if (it != starting.end() && it->second != i && !has_previous[it->second] &&
                continues(spans[i], spans[it->second])) {
                next[i] = it->second;
                has_previous[it->second] = true;
            }
        }
        std::vector<bool> done(spans.size(), false);
        const auto walk = [&](std::size_t first) {
            Span joined = spans[first];
            done[first] = true;
            for (std::size_t j = next[first]; j < spans.size() && !done[j]; j = next[j]) {
                joined.b = spans[j].b;
                joined.zb = spans[j].zb;
                done[j] = true;
            }
            add_edge(joined);
        };
        for (std::size_t i = 0; i < spans.size(); ++i)
            if (!has_previous[i])
                walk(i);
        for (std::size_t i = 0; i < spans.size(); ++i)
            if (!done[i])
                walk(i);  // a closed loop of continuing spans (not expected)
    }

    // The wave pieces of a joined edge: its part inside the disc of radius
    // outer, cut into equal pieces of at most max_edge_over_sigma sigma (the
    // PLA's linear amplitude along each), at most 2^max_subdivision_depth of them.
    void add_edge(const Span& span) {
        const glm::dvec2 a = span.a, b = span.b;
        double s0 = 0.0, s1 = 0.0;
        if (!clip_segment_to_disk(a, b, outer, s0, s1))
            return;  // misses the disc, or end-on: carries nothing
        const double za = span.za, zb = span.zb;
        const double inside = (s1 - s0) * glm::length(b - a);
        const double most = std::ldexp(1.0, std::clamp(settings.max_subdivision_depth, 0, 30));
        const int n = static_cast<int>(
            std::clamp(std::ceil(inside / (settings.max_edge_over_sigma * out.sigma)), 1.0, most));
        for (int j = 0; j < n; ++j) {
            const double t0 = s0 + (s1 - s0) * j / n, t1 = s0 + (s1 - s0) * (j + 1) / n;
            const glm::dvec2 q0 = a + t0 * (b - a), q1 = a + t1 * (b - a);
            EdgePiece e;
            e.e = q1 - q0;
            if (!(glm::length(e.e) > 0.0))
                continue;
            e.v = 0.5 * (q0 + q1);
            e.a = amplitude(q0);
            e.b = amplitude(q1);
            e.mask_length = std::max(span.mask_length, glm::length(e.e));
            e.z = za + 0.5 * (t0 + t1) * (zb - za);
            e.g = span.slope;
            e.crease = span.crease;
            out.edges.push_back(e);
        }
    }

    FaceMoments moments{out.sigma, outer};  // of the faces added
};

// Depth gradient of the plane with normal n: z = g.q + const, n.d != 0.
glm::dvec2 slope_of(const glm::dvec3& n, const Aperture& frame) {
    const double nd = glm::dot(n, frame.d);
    return {-glm::dot(n, frame.t) / nd, -glm::dot(n, frame.b) / nd};
}

// The mask of a silhouette edge belongs to the whole straight edge it is
// part of (docs/ALGORITHM.md section 4), and a mesh cuts one straight edge into
// many triangle edges (a tessellated plate). Silhouette edges that share an
// endpoint and lie on one line are joined into chains; each edge gets the
// chain's chord through the footprint disc, the lit part of the geometric
// edge. Shared endpoints come from the same vertex, so their projections
// are bitwise equal: an exact map finds them.
void chain_mask_lengths(std::vector<Piece>& pieces, const Builder& b) {
    struct Edge {
        std::size_t piece;
        int i;
        glm::dvec2 from, to;
    };
    std::vector<Edge> edges;
    for (std::size_t p = 0; p < pieces.size(); ++p)
        for (int i = 0; i < 3; ++i)
            if (pieces[p].silhouette[i])
                edges.push_back(
                    {p, i, b.project(pieces[p].v[i]), b.project(pieces[p].v[(i + 1) % 3])});
    std::vector<std::size_t> parent(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e)
        parent[e] = e;
    auto root = [&](std::size_t e) {
        while (parent[e] != e)
            e = parent[e] = parent[parent[e]];
        return e;
    };
    std::map<std::pair<double, double>, std::vector<std::size_t>> at;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        at[{edges[e].from.x, edges[e].from.y}].push_back(e);
        at[{edges[e].to.x, edges[e].to.y}].push_back(e);
    }
    auto direction = [&](std::size_t e) {
        const glm::dvec2 d = edges[e].to - edges[e].from;
        const double len = glm::length(d);
        return len > 0.0 ? d / len : glm::dvec2(0.0);
    };
    for (const auto& [point, list] : at)
        for (std::size_t x = 0; x < list.size(); ++x)
            for (std::size_t y = x + 1; y < list.size(); ++y) {
                const glm::dvec2 u = direction(list[x]), v = direction(list[y]);
                if (std::abs(u.x * v.y - u.y * v.x) < 1e-9 && glm::dot(u, u) > 0.0)
                    parent[root(list[x])] = root(list[y]);
            }
    // Each chain's extent along its line.
    std::map<std::size_t, std::pair<double, double>> extent;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const std::size_t r = root(e);
        const glm::dvec2 o = edges[r].from, u = direction(r);
        const double a = glm::dot(edges[e].from - o, u), c = glm::dot(edges[e].to - o, u);
        auto it = extent.find(r);
        if (it == extent.end())
            extent[r] = {std::min(a, c), std::max(a, c)};
        else
            it->second = {std::min({it->second.first, a, c}), std::max({it->second.second, a, c})};
    }
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const std::size_t r = root(e);
        const glm::dvec2 o = edges[r].from, u = direction(r);
        const auto [lo, hi] = extent[r];
        const glm::dvec2 a = o + lo * u, c = o + hi * u;
        double s0 = 0.0, s1 = 0.0;
        pieces[edges[e].piece].mask_length[edges[e].i] =
            clip_segment_to_disk(a, c, b.radius, s0, s1) ? (s1 - s0) * (hi - lo) : 0.0;
    }
}

// A front face: its normal n (any length) faces the beam. Within 1e-12 of
// edge-on the sign of n.d is rounding noise (the side of a box aligned with
// the beam), and the face counts as seen edge-on: not front.
bool is_front(const glm::dvec3& n, const glm::dvec3& d) {
    return glm::dot(n, d) < -1e-12 * glm::length(n);
}

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

bool clip_segment_to_disk(glm::dvec2 a, glm::dvec2 b, double r, double& s0, double& s1) {
    const glm::dvec2 e = b - a;
    const double A = glm::dot(e, e), B = glm::dot(a, e), C = glm::dot(a, a) - r * r;
    const double disc = B * B - A * C;
    if (!(A > 0.0) || disc < 0.0)
        return false;
    const double root = std::sqrt(disc);
    s0 = std::max(0.0, (-B - root) / A);
    s1 = std::min(1.0, (-B + root) / A);
    return s1 > s0;
}

void beam_frame(const glm::dvec3& d, glm::dvec3& t, glm::dvec3& b) {
    // Duff et al. 2017 (as core/frame.h), in double.
    const double sign = std::copysign(1.0, d.z);
    const double a = -1.0 / (sign + d.z);
    const double c = d.x * d.y * a;
    t = glm::dvec3(1.0 + sign * d.x * d.x * a, sign * c, -sign * d.x);
    b = glm::dvec3(c, sign + d.y * d.y * a, -d.y);
}

Aperture build_aperture(const std::vector<FootprintTriangle>& triangles, const Beam& beam,
                        const ApertureSettings& settings) {
    Aperture out;
    out.d = glm::normalize(beam.d);
    beam_frame(out.d, out.t, out.b);
    out.k = beam.k();
    out.sigma = beam.sigma_m;
    out.p = beam.p;
    out.footprint_radius = settings.footprint_sigmas * beam.sigma_m;
    Builder builder{settings, out, out.footprint_radius,
                    out.footprint_radius + kEdgeMarginSigmas * beam.sigma_m};
    std::vector<Piece> pieces;
    pieces.reserve(triangles.size());
    for (const FootprintTriangle& tri : triangles) {
        Piece piece;
        bool ok = true;
        for (int i = 0; i < 3; ++i) {
            piece.v[i] = tri.v[i] - beam.p;  // local coordinates first
            ok = ok && finite(piece.v[i]);
        }
        const glm::dvec3 n = glm::cross(piece.v[1] - piece.v[0], piece.v[2] - piece.v[0]);
        // Front faces only (is_front).
        if (!ok || !(glm::dot(n, n) > 0.0) || !is_front(n, out.d))
            continue;  // degenerate or back face
        piece.slope = slope_of(n, out);
        for (int i = 0; i < 3; ++i) {
            const auto& nn = tri.neighbour_normal[i];
            // Silhouette: no neighbour, or the neighbour is not a front face
            // (same test). A crease between front faces of different slope
            // carries a wave from each face (edge_wave.h).
            const bool front_neighbour = nn && is_front(*nn, out.d);
            piece.crease[i] = front_neighbour && glm::length(slope_of(*nn, out) - piece.slope) >
                                                     settings.crease_slope_tolerance;
            piece.silhouette[i] = !front_neighbour || piece.crease[i];
            piece.mask_length[i] = 0.0;  // set by chain_mask_lengths below
        }
        pieces.push_back(piece);
    }
    chain_mask_lengths(pieces, builder);
    for (const Piece& piece : pieces)
        builder.add(piece);
    builder.add_edges();
    if (out.edges.empty()) {
        out.triangles.clear();
        return out;
    }
    const BeamMoments m = builder.moments.total();
    out.power = m.power;
    for (int i = 0; i < 4; ++i)
        out.second_moment[i] = m.second_moment[i];
    const cdouble integral = m.amplitude;  // sum_t int phi, m
    out.psi0 = out.k / kTwoPiD * integral;
    if (std::abs(integral) > 0.0)
        for (int i = 0; i < 4; ++i)
            out.inverse_peak_covariance[i] =
                2.0 * out.k * out.k * (out.second_moment[i] / integral).real();
    return out;
}

cdouble lobe_field(const Aperture& aperture, glm::dvec2 xi) {
    cdouble sum = 0.0;
    for (const EdgePiece& e : aperture.edges)
        sum += edge_wave(e, xi, aperture.k);
    return sum;
}

double lobe_density_xi(const Aperture& aperture, glm::dvec2 xi) {
    if (aperture.empty() || !(aperture.power > 0.0) || !(glm::dot(xi, xi) < 1.0))
        return 0.0;
    return std::norm(lobe_field(aperture, xi)) / aperture.power;
}

}  // namespace fsdiff::diffraction
