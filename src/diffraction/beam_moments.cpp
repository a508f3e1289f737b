#include "diffraction/beam_moments.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "diffraction/aperture.h"

namespace fsdiff::diffraction {

namespace {

// 8-point Gauss-Legendre on [-1, 1].
constexpr int kPoints = 8;
constexpr double kNodes[kPoints] = {-0.9602898564975363, -0.7966664774136268, -0.5255324099163290,
                                    -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                    0.7966664774136268,  0.9602898564975363};
constexpr double kWeights[kPoints] = {0.1012285362903762, 0.2223810344533745, 0.3137066458778874,
                                      0.3626837833783620, 0.3626837833783620, 0.3137066458778874,
                                      0.2223810344533745, 0.1012285362903762};

// The three radial ratios at y = r^2 / (4 sigma^2) from one expm1:
// G(r) / r^2 for |phi|^2 and for phi, G(r) / r^4 for r^2 phi, without their
// constant factors: (1 - e^-2y) / (2 y), (1 - e^-y) / y and
// (1 - e^-y (1 + y)) / (2 y^2) (a series where that difference cancels).
struct Ratios {
    double power, amplitude, moment;
};
Ratios ratios(double y) {
    if (y < 1e-3) {
        return {1.0 - y + 2.0 * y * y / 3.0 - y * y * y / 3.0,
                1.0 - y / 2.0 + y * y / 6.0 - y * y * y / 24.0,
                0.25 - y / 6.0 + y * y / 16.0 - y * y * y / 60.0};
    }
    const double m = std::expm1(-y);  // e^-y - 1
    return {-m * (2.0 + m) / (2.0 * y), -m / y, (-m - y * (1.0 + m)) / (2.0 * y * y)};
}

struct Radial {
    double sigma, radius;
    double amp_norm;  // 1 / sqrt(2 pi sigma^2), m^-1
    // G(R) of the three integrands at the disc's rim.
    double power_rim, amplitude_rim, moment_rim;
};

double cross(glm::dvec2 a, glm::dvec2 b) {
    return a.x * b.y - a.y * b.x;
}

void add_arc(const Radial& r, glm::dvec2 p, glm::dvec2 q, BeamMoments& m) {
    // The fan between rays through p and q, cut at the rim: G(R) times the
    // angular integrals of 1 and of (cos, sin)(cos, sin)^T.
    const double a = std::atan2(p.y, p.x);
    const double delta = std::atan2(cross(p, q), glm::dot(p, q));
    const double b = a + delta;
    m.power += r.power_rim * delta;
    m.amplitude += r.amplitude_rim * delta;
    const double s2 = 0.25 * (std::sin(2.0 * b) - std::sin(2.0 * a));
    const double sc = 0.5 * (std::sin(b) * std::sin(b) - std::sin(a) * std::sin(a));
    m.second_moment[0] += r.moment_rim * (0.5 * delta + s2);
    m.second_moment[1] += r.moment_rim * sc;
    m.second_moment[2] += r.moment_rim * sc;
    m.second_moment[3] += r.moment_rim * (0.5 * delta - s2);
}

void add_inside(const Radial& r, glm::dvec2 a, glm::dvec2 b, double t0, double t1, BeamMoments& m) {
    const glm::dvec2 e = b - a;
    const double c = cross(a, b);  // d theta / dt = c / |u(t)|^2
    const double length = (t1 - t0) * glm::length(e);
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / (2.0 * r.sigma))));
    const double h = (t1 - t0) / pieces;
    const double inv4s2 = 1.0 / (4.0 * r.sigma * r.sigma);
    for (int p = 0; p < pieces; ++p)
        for (int i = 0; i < kPoints; ++i) {
            const double t = t0 + h * (p + 0.5 * (kNodes[i] + 1.0));
            const double w = 0.5 * h * kWeights[i] * c;
            const glm::dvec2 u = a + t * e;
            const Ratios f = ratios(glm::dot(u, u) * inv4s2);
            m.power += w * f.power * inv4s2 / kPiD;
            m.amplitude += w * r.amp_norm * 0.5 * f.amplitude;
            const double g = w * r.amp_norm * f.moment;
            m.second_moment[0] += g * u.x * u.x;
            m.second_moment[1] += g * u.x * u.y;
            m.second_moment[2] += g * u.x * u.y;
            m.second_moment[3] += g * u.y * u.y;
        }
}

// The fan (0, a, b) within the disc, signed (positive for a counter-clockwise fan).
void add_fan(const Radial& r, glm::dvec2 a, glm::dvec2 b, BeamMoments& m) {
    if (cross(a, b) == 0.0)
        return;  // a, b and the origin are collinear: no area
    double s0 = 0.0, s1 = 0.0;
    if (!clip_segment_to_disk(a, b, r.radius, s0, s1)) {
        add_arc(r, a, b, m);
        return;
    }
    const glm::dvec2 e = b - a;
    if (s0 > 0.0)
        add_arc(r, a, a + s0 * e, m);
    add_inside(r, a, b, s0, s1, m);
    if (s1 < 1.0)
        add_arc(r, a + s1 * e, b, m);
}

std::uint64_t bits(double x) {
    std::uint64_t u = 0;
    std::memcpy(&u, &x, sizeof u);
    return u;
}

// A mix of the endpoints' bits (splitmix64's finaliser over each word).
std::uint64_t hash_edge(glm::dvec2 a, glm::dvec2 b) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const double x : {a.x, a.y, b.x, b.y}) {
        std::uint64_t z = h ^ bits(x);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        h = z ^ (z >> 31);
    }
    return h;
}

}  // namespace

FaceMoments::FaceMoments(double sigma, double radius) : sigma_(sigma), radius_(radius) {}

void FaceMoments::add_triangle(const std::array<glm::dvec2, 3>& u) {
    const int orientation = cross(u[1] - u[0], u[2] - u[0]) < 0.0 ? -1 : 1;
    for (int i = 0; i < 3; ++i) {
        const glm::dvec2 a = u[i], b = u[(i + 1) % 3];
        // Stored from the lexicographically smaller end; the weight carries
        // the direction and the triangle's orientation.
        const bool forward = a.x < b.x || (a.x == b.x && a.y < b.y);
        edges_.push_back({forward ? a : b, forward ? b : a, forward ? orientation : -orientation});
    }
}

BeamMoments FaceMoments::total() {
    // Net weights per edge in an open-addressing table (keys bitwise: the
    // same vertices), then the fans of the edges that do not cancel, in
    // table order (deterministic for a given input).
    std::size_t capacity = 16;
    while (capacity < 2 * edges_.size())
        capacity *= 2;
    std::vector<std::int64_t> slot(capacity, -1);  // index into edges_ of the slot's first edge
    for (std::size_t i = 0; i < edges_.size(); ++i) {
        Edge& e = edges_[i];
        std::size_t h = static_cast<std::size_t>(hash_edge(e.a, e.b)) & (capacity - 1);
        while (true) {
            if (slot[h] < 0) {
                slot[h] = static_cast<std::int64_t>(i);
                break;
            }
            Edge& first = edges_[static_cast<std::size_t>(slot[h])];
            if (bits(first.a.x) == bits(e.a.x) && bits(first.a.y) == bits(e.a.y) &&
                bits(first.b.x) == bits(e.b.x) && bits(first.b.y) == bits(e.b.y)) {
                first.weight += e.weight;
                e.weight = 0;
                break;
            }
            h = (h + 1) & (capacity - 1);
        }
    }
    Radial r;
    r.sigma = sigma_;
    r.radius = radius_;
    r.amp_norm = 1.0 / std::sqrt(2.0 * kPiD * sigma_ * sigma_);
    const double y = radius_ * radius_ / (4.0 * sigma_ * sigma_);
    r.power_rim = -std::expm1(-2.0 * y) / (2.0 * kPiD);
    r.amplitude_rim = r.amp_norm * 2.0 * sigma_ * sigma_ * -std::expm1(-y);
    r.moment_rim = r.amp_norm * 8.0 * std::pow(sigma_, 4) * (-std::expm1(-y) - y * std::exp(-y));
    BeamMoments sum;
    for (const std::int64_t index : slot) {
        if (index < 0)
            continue;
        const Edge& e = edges_[static_cast<std::size_t>(index)];
        if (e.weight == 0)
            continue;
        BeamMoments fan;
        add_fan(r, e.a, e.b, fan);
        sum.power += e.weight * fan.power;
        sum.amplitude += e.weight * fan.amplitude;
        for (int c = 0; c < 4; ++c)
            sum.second_moment[c] += e.weight * fan.second_moment[c];
    }
    return sum;
}

BeamMoments triangle_moments(const std::array<glm::dvec2, 3>& u, double sigma, double radius) {
    FaceMoments faces(sigma, radius);
    faces.add_triangle(u);
    return faces.total();
}

}  // namespace fsdiff::diffraction
