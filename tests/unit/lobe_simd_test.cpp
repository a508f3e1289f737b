// The SIMD lobe field (src/diffraction/lobe_simd.h) against the double
// reference (edge_wave, lobe_field): single edges over eleven decades of
// |zeta|, apertures from build_aperture on grids of xi, edge counts around
// the lane count and the block size, on every Highway target compiled into
// the kernel that this CPU runs. Tolerance: 1e-5 of max |psi_hat| over the
// directions of one case.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "diffraction/aperture.h"
#include "diffraction/lobe_simd.h"
#include "hwy/targets.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/lobe_configurations.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9, kSigma = 25 * kLambda;
constexpr double kK = 2 * M_PI / kLambda;
constexpr double kTolerance = 1e-5;

// Hands the choice of target back to Highway when a test ends, failed or not.
struct TargetGuard {
    ~TargetGuard() { hwy::SetSupportedTargetsForTest(0); }
};

// The targets compiled into the kernel that this CPU can run.
std::vector<std::int64_t> runnable_targets() {
    hwy::SetSupportedTargetsForTest(0);
    const std::int64_t cpu = hwy::SupportedTargets();
    std::vector<std::int64_t> out;
    for (std::int64_t t : LobeSimd::compiled_targets())
        if (t & cpu)
            out.push_back(t);
    return out;
}

// Makes field() dispatch to `target` and checks that it does.
void use_target(std::int64_t target) {
    hwy::SetSupportedTargetsForTest(target);
    REQUIRE(std::string(LobeSimd::target_name()) == hwy::TargetName(target));
}

// max |f - ref| / max |ref| over the directions.
struct Error {
    double diff = 0, scale = 0;
    double relative() const { return scale > 0 ? diff / scale : diff; }
};

Error compare(const std::vector<cdouble>& reference, const std::function<cdouble(glm::dvec2)>& f,
              const std::vector<glm::dvec2>& xis) {
    Error err;
    for (std::size_t i = 0; i < xis.size(); ++i) {
        const cdouble v = f(xis[i]);
        REQUIRE(std::isfinite(v.real()));
        REQUIRE(std::isfinite(v.imag()));
        err.diff = std::max(err.diff, std::abs(v - reference[i]));
        err.scale = std::max(err.scale, std::abs(reference[i]));
    }
    return err;
}

// Three square grids (half widths 0.05, 0.3 and 0.99: the central peak is
// ~1 / (k sigma) = 0.006 wide), directions with |xi| < 1.
std::vector<glm::dvec2> xi_grid(int n = 25) {
    std::vector<glm::dvec2> out;
    for (double half : {0.05, 0.3, 0.99})
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const glm::dvec2 xi(half * (2.0 * (i + 0.37) / n - 1.0),
                                    half * (2.0 * (j + 0.61) / n - 1.0));
                if (glm::dot(xi, xi) < 1.0)
                    out.push_back(xi);
            }
    return out;
}

std::vector<cdouble> reference_field(const std::vector<EdgePiece>& edges,
                                     const std::vector<glm::dvec2>& xis) {
    std::vector<cdouble> out;
    for (const glm::dvec2& xi : xis) {
        cdouble sum = 0.0;
        for (const EdgePiece& e : edges)
            sum += edge_wave(e, xi, kK);
        out.push_back(sum);
    }
    return out;
}

// The beam of the lobe tests: along +z, lambda = 500 nm, sigma = 25 lambda.
Beam test_beam() {
    return test::lobe_test_beam(25);
}

glm::dvec3 rotate_x(const glm::dvec3& v, double angle) {
    return {v.x, std::cos(angle) * v.y - std::sin(angle) * v.z,
            std::sin(angle) * v.y + std::cos(angle) * v.z};
}

glm::dvec3 rotate_y(const glm::dvec3& v, double angle) {
    return {std::cos(angle) * v.x + std::sin(angle) * v.z, v.y,
            -std::sin(angle) * v.x + std::cos(angle) * v.z};
}

// A plate with a hole: the annulus between regular `sides`-gons of radius
// r_in (the hole, inside the footprint) and r_out (beyond it), facing -z,
// then turned by `tilt` about the y axis. Quad i (inner h_i, h_i+1, outer
// o_i, o_i+1) is the triangles (h_i, o_i+1, o_i) and (h_i, h_i+1, o_i+1);
// only the hole's edges h_i -> h_i+1 and the outer rim are boundaries.
std::vector<FootprintTriangle> plate_with_hole(int sides, double r_in, double r_out, double tilt) {
    auto at = [&](double r, int i) {
        const double a = 2 * M_PI * i / sides;
        return rotate_y(glm::dvec3(r * std::cos(a), r * std::sin(a), 0.0), tilt);
    };
    const glm::dvec3 n = rotate_y(glm::dvec3(0, 0, -1), tilt);
    std::vector<FootprintTriangle> out;
    for (int i = 0; i < sides; ++i) {
        const glm::dvec3 h0 = at(r_in, i), h1 = at(r_in, i + 1), o0 = at(r_out, i),
                         o1 = at(r_out, i + 1);
        out.push_back({{h0, o1, o0}, {n, std::nullopt, n}});
        out.push_back({{h0, h1, o1}, {std::nullopt, n, n}});
    }
    return out;
}

struct NamedAperture {
    std::string name;
    Aperture aperture;
};

std::vector<NamedAperture> test_apertures() {
    std::vector<NamedAperture> out;
    const double s = kSigma;
    out.push_back({"square plate",
                   build_aperture(test::facing_rectangle(-1.1 * s, 1.1 * s, -1.1 * s, 1.1 * s),
                                  test_beam())});
    out.push_back(
        {"offset rectangle",
         build_aperture(test::facing_rectangle(0.3 * s, 1.7 * s, -0.9 * s, 0.4 * s), test_beam())});
    {
        const glm::dvec3 a(-0.6 * s, -0.5 * s, 0), b(0.9 * s, -0.2 * s, 0), c(0.1 * s, 0.8 * s, 0);
        out.push_back({"triangle", build_aperture({{{a, c, b}, {}}}, test_beam())});
    }
    {
        // Tilted by 60 degrees about x: g = (0, tan 60), so |g| > 1 and the
        // face's specular direction (xi' = 0) lies at |xi| = 0.87, inside the grid.
        std::vector<FootprintTriangle> plate =
            test::facing_rectangle(-1.0 * s, 1.5 * s, -1.2 * s, 1.4 * s);
        for (FootprintTriangle& t : plate) {
            for (glm::dvec3& v : t.v)
                v = rotate_x(v, M_PI / 3) + glm::dvec3(0, 0, 0.4 * s);
            for (auto& nn : t.neighbour_normal)
                if (nn)
                    nn = rotate_x(*nn, M_PI / 3);
        }
        out.push_back({"plate tilted by 60 degrees", build_aperture(plate, test_beam())});
    }
    {
        // Each hole edge (0.25 sigma) cut into 3 pieces, and the rim within
        // R_f + sigma into pieces of 0.1 sigma: several blocks of every lane count.
        ApertureSettings fine;
        fine.max_edge_over_sigma = 0.1;
        out.push_back(
            {"tilted plate with a 40-gon hole",
             build_aperture(plate_with_hole(40, 1.6 * s, 4.0 * s, 0.35), test_beam(), fine)});
    }
    return out;
}

std::string target_list(const std::vector<std::int64_t>& targets) {
    std::ostringstream s;
    for (std::int64_t t : targets)
        s << hwy::TargetName(t) << ' ';
    return s.str();
}

}  // namespace

TEST_CASE("lobe simd: the targets compiled, runnable here and chosen by default",
          "[diffraction][simd]") {
    TargetGuard guard;
    const std::vector<std::int64_t> runnable = runnable_targets();
    REQUIRE(!runnable.empty());
    // Highway lists better targets at lower bits: the first runnable one is
    // what dispatch picks when left alone.
    const std::string chosen = LobeSimd::target_name();
    CHECK(chosen == hwy::TargetName(runnable.front()));
    WARN("lobe simd: compiled " << target_list(LobeSimd::compiled_targets()) << "| runnable here "
                                << target_list(runnable) << "| dispatch uses " << chosen << " ("
                                << LobeSimd::lanes() << " float lanes)");
}

TEST_CASE("lobe simd: single edges, |zeta| from 1e-6 to 1e5, zeta_x = 0 and zeta = 0",
          "[diffraction][simd]") {
    TargetGuard guard;
    const std::vector<std::int64_t> targets = runnable_targets();
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double amp = 1.0 / std::sqrt(2 * M_PI * kSigma * kSigma);  // the beam's peak, m^-1
    std::vector<double> worst(targets.size(), 0.0);
    double worst_scalar = 0.0;
    for (int trial = 0; trial < 80; ++trial) {
        // k |e| from 5 to 3e5: |zeta| = k |e| |xi| reaches 1e5 only for long edges.
        const double kl = std::exp(std::log(5.0) + uni(rng) * std::log(3e5 / 5.0));
        const double len = kl / kK;
        // Every fourth edge is along y with xi and g along its normal x:
        // zeta_x' = k (0 xi'_x + |e| xi'_y) is then 0 exactly.
        const bool axis = trial % 4 == 0;
        const double angle = 2 * M_PI * uni(rng);
        EdgePiece e;
        e.e = axis ? glm::dvec2(0.0, len) : len * glm::dvec2(std::cos(angle), std::sin(angle));
        const double rv = 3 * kSigma * std::sqrt(uni(rng)), av = 2 * M_PI * uni(rng);
        e.v = rv * glm::dvec2(std::cos(av), std::sin(av));  // k |v| up to 470 rad
        e.z = 3 * kSigma * (2 * uni(rng) - 1);
        e.a = amp * cdouble(gauss(rng), gauss(rng));
        e.b = amp * cdouble(gauss(rng), gauss(rng));
        const double scale = trial % 5 == 0 ? 0.5 : std::exp(uni(rng) * std::log(32.0));
        e.mask_length = scale * len;  // 0.5: shorter than the piece, the mask scale stays 1
        if (trial % 3 != 0) {         // two edges in three bound a sloped face
            const double gx = 3 * uni(rng) - 1.5, gy = 3 * uni(rng) - 1.5;
            e.g = axis ? glm::dvec2(gx, 0.0) : glm::dvec2(gx, gy);
        }

        const glm::dvec2 t = e.e / len, m(t.y, -t.x);
        std::vector<glm::dvec2> xis = {glm::dvec2(0.0)};
        for (double r = 1e-6; r <= 1.0001e5; r *= std::pow(10.0, 0.25)) {
            const double phis[] = {M_PI / 2, 0.0, 2 * M_PI * uni(rng), 2 * M_PI * uni(rng)};
            for (double phi : phis) {
                // xi for the direct canonical point zeta = r (cos phi, sin phi).
                const glm::dvec2 xi = axis && phi == M_PI / 2
                                          ? r / kl * m  // zeta_x = 0 exactly
                                          : r / kl * (std::cos(phi) * t + std::sin(phi) * m);
                if (glm::length(xi) < 0.99)
                    xis.push_back(xi);
            }
        }
        std::vector<cdouble> ref;
        for (const glm::dvec2& xi : xis)
            ref.push_back(edge_wave(e, xi, kK));
        const LobeSimd simd({e}, kK);
        INFO("trial " << trial << ": k|e| " << kl << ", mask scale " << scale << ", g (" << e.g.x
                      << ", " << e.g.y << ")");
        // zeta = 0 exactly (xi = 0): 0 in both.
        CHECK(ref[0] == 0.0);
        for (std::size_t i = 0; i < targets.size(); ++i) {
            use_target(targets[i]);
            INFO("target " << hwy::TargetName(targets[i]));
            CHECK(simd.field(glm::dvec2(0.0)) == 0.0);
            const double err = compare(
                                   ref, [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
                                   .relative();
            CHECK(err <= kTolerance);
            worst[i] = std::max(worst[i], err);
        }
        const double err = compare(
                               ref, [&](glm::dvec2 xi) { return simd.field_scalar(xi); }, xis)
                               .relative();
        CHECK(err <= kTolerance);
        worst_scalar = std::max(worst_scalar, err);
    }
    std::ostringstream s;
    for (std::size_t i = 0; i < targets.size(); ++i)
        s << hwy::TargetName(targets[i]) << ' ' << worst[i] << ", ";
    WARN("lobe simd, single edges: worst error / max|psi_hat|: " << s.str() << "scalar loop "
                                                                 << worst_scalar);
}

TEST_CASE("lobe simd: a sloped edge next to its specular direction xi' = 0",
          "[diffraction][simd]") {
    // For |g| > 1 the face's specular direction xi = c(xi) g lies at
    // |xi| = 2 |g| / (1 + |g|^2) along g. Approaching it, zeta' -> 0 while
    // xi - c g cancels: the kernel forms xi' in double (lobe_simd.h), so it
    // follows the reference down to |zeta'| ~ 1e-6.
    TargetGuard guard;
    EdgePiece e;
    e.e = glm::dvec2(0.7, 0.5) * kSigma;
    e.v = glm::dvec2(-0.9, 1.3) * kSigma;
    e.z = 0.8 * kSigma;
    e.a = cdouble(2.0e4, -0.7e4);
    e.b = cdouble(-0.4e4, 1.1e4);
    e.mask_length = 3 * glm::length(e.e);
    e.g = glm::dvec2(0.9, -1.2);  // |g| = 1.5
    const double gl = glm::length(e.g);
    const glm::dvec2 spec = 2 * gl / (1 + gl * gl) * (e.g / gl);
    REQUIRE(glm::length(spec - depth_phase_factor(spec) * e.g) < 1e-15);
    std::vector<glm::dvec2> xis;
    for (double d = 1e-1; d > 1e-9; d /= 3)
        for (double a : {0.0, 1.0, 2.5, 4.0})
            xis.push_back(spec + d * glm::dvec2(std::cos(a), std::sin(a)));
    const std::vector<cdouble> ref = reference_field({e}, xis);
    const LobeSimd simd({e}, kK);
    // The masked alphas are bounded by s / (2 pi sqrt 6) (and alpha1 by a
    // quarter of it), whatever the direction: at the specular point itself
    // the limit depends on the direction of approach, and only bounded
    // finite values are required.
    const double s = 3.0, len = glm::length(e.e);
    const double bound = kK * len * len * s / (2 * M_PI * std::sqrt(6.0)) *
                         (0.25 * std::abs(e.a - e.b) + 0.5 * std::abs(e.a + e.b));
    for (std::int64_t target : runnable_targets()) {
        use_target(target);
        INFO("target " << hwy::TargetName(target));
        CHECK(compare(
                  ref, [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
                  .relative() <= kTolerance);
        const cdouble at = simd.field(spec);
        CHECK(std::isfinite(at.real()));
        CHECK(std::isfinite(at.imag()));
        CHECK(std::abs(at) <= bound);
    }
    CHECK(std::abs(edge_wave(e, spec, kK)) <= bound);
}

TEST_CASE("lobe simd: apertures from build_aperture on grids of xi", "[diffraction][simd]") {
    TargetGuard guard;
    const std::vector<std::int64_t> targets = runnable_targets();
    const std::vector<glm::dvec2> xis = xi_grid();
    for (const NamedAperture& na : test_apertures()) {
        const Aperture& ap = na.aperture;
        INFO(na.name << ": " << ap.edges.size() << " edges");
        REQUIRE(!ap.edges.empty());
        if (na.name.find("hole") != std::string::npos) {
            CHECK(ap.edges.size() >= 100);
            CHECK(ap.edges.size() <= 400);
        }
        std::vector<cdouble> ref;
        for (const glm::dvec2& xi : xis)
            ref.push_back(lobe_field(ap, xi));
        const LobeSimd simd(ap.edges, ap.k);
        REQUIRE(simd.size() == ap.edges.size());
        std::ostringstream s;
        std::vector<cdouble> best;  // the first (best) target's values
        for (std::int64_t target : targets) {
            use_target(target);
            INFO("target " << hwy::TargetName(target));
            const double err = compare(
                                   ref, [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
                                   .relative();
            CHECK(err <= kTolerance);
            s << hwy::TargetName(target) << ' ' << err << ", ";
            // The targets agree with each other as they do with the reference.
            if (best.empty()) {
                for (const glm::dvec2& xi : xis)
                    best.push_back(simd.field(xi));
            } else {
                CHECK(compare(
                          best, [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
                          .relative() <= kTolerance);
            }
        }
        const double err_scalar =
            compare(
                ref, [&](glm::dvec2 xi) { return simd.field_scalar(xi); }, xis)
                .relative();
        CHECK(err_scalar <= kTolerance);
        WARN("lobe simd, " << na.name << " (" << ap.edges.size()
                           << " edges): error / max|psi_hat|: " << s.str() << "scalar loop "
                           << err_scalar);
    }
}

TEST_CASE("lobe simd: the tolerance detects a 1e-4 error in one edge's amplitudes",
          "[diffraction][simd]") {
    // The comparison above could not pass a wrong kernel: the reference with
    // one edge's a and b off by 1e-4 (relative) is already outside it. The
    // edge is the one with the largest wave on the grid.
    const NamedAperture plate = test_apertures().front();
    const Aperture& ap = plate.aperture;
    const std::vector<glm::dvec2> xis = xi_grid(15);
    std::size_t loudest = 0;
    double loudest_max = 0.0;
    for (std::size_t j = 0; j < ap.edges.size(); ++j)
        for (const glm::dvec2& xi : xis) {
            const double v = std::abs(edge_wave(ap.edges[j], xi, ap.k));
            if (v > loudest_max) {
                loudest_max = v;
                loudest = j;
            }
        }
    std::vector<EdgePiece> perturbed = ap.edges;
    perturbed[loudest].a *= 1 + 1e-4;
    perturbed[loudest].b *= 1 + 1e-4;
    const LobeSimd simd(ap.edges, ap.k);
    const double exact_err =
        compare(
            reference_field(ap.edges, xis), [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
            .relative();
    const double perturbed_err =
        compare(
            reference_field(perturbed, xis), [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
            .relative();
    INFO("against the reference " << exact_err << ", against the perturbed one " << perturbed_err);
    CHECK(exact_err <= kTolerance);
    CHECK(perturbed_err > kTolerance);
    CHECK(perturbed_err > 10 * exact_err);
}

TEST_CASE("lobe simd: edge counts around the lane count and the block size, padding adds 0",
          "[diffraction][simd]") {
    TargetGuard guard;
    // Enough edges for every count below: the holed plate and the square.
    std::vector<EdgePiece> all;
    for (const NamedAperture& na : test_apertures())
        all.insert(all.end(), na.aperture.edges.begin(), na.aperture.edges.end());
    REQUIRE(all.size() >= 300);
    const std::vector<glm::dvec2> xis = xi_grid(7);
    EdgePiece zero_length = all[3];
    zero_length.e = glm::dvec2(0.0);
    for (std::int64_t target : runnable_targets()) {
        use_target(target);
        const std::size_t lanes = LobeSimd::lanes();
        INFO("target " << hwy::TargetName(target) << ", " << lanes << " lanes");
        CHECK(LobeSimd(std::vector<EdgePiece>{}, kK).field(glm::dvec2(0.1, 0.0)) == 0.0);
        for (std::size_t count :
             {std::size_t{1}, lanes - 1, lanes, lanes + 1, 2 * lanes + 1, std::size_t{15},
              std::size_t{16}, std::size_t{17}, std::size_t{255}, std::size_t{256},
              std::size_t{257}, std::size_t{300}}) {
            if (count == 0)
                continue;  // lanes - 1 on the scalar target: the empty case is above
            INFO(count << " edges");
            const std::vector<EdgePiece> edges(all.begin(), all.begin() + count);
            const LobeSimd simd(edges, kK);
            CHECK(
                compare(
                    reference_field(edges, xis), [&](glm::dvec2 xi) { return simd.field(xi); }, xis)
                    .relative() <= kTolerance);
            // Zero-length edges are stored as padding: appending them, even
            // across a block boundary, changes no bit of the sum.
            std::vector<EdgePiece> padded = edges;
            padded.insert(padded.end(), 2 * lanes + 7, zero_length);
            const LobeSimd simd_padded(padded, kK);
            for (const glm::dvec2& xi : xis)
                CHECK(simd_padded.field(xi) == simd.field(xi));
        }
    }
}
