// Timings of the diffraction lobe (docs/BENCHMARKS.md):
//   1. the field psi_hat(xi) = sum_j psi_hat_j(xi), in nanoseconds per edge
//      per direction, for the double reference lobe_field, the float scalar
//      loop LobeSimd::field_scalar and the SIMD kernel LobeSimd::field on
//      every Highway target this CPU runs;
//   2. build_aperture against the number of triangles handed to it.
// Prints markdown tables. Usage: fsdiff_lobe_bench [repetitions] (default 7;
// every entry is the median over the repetitions).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "diffraction/aperture.h"
#include "diffraction/lobe_simd.h"
#include "geometry/footprint_query.h"
#include "hwy/targets.h"
#include "tests/support/diffraction_shapes.h"
#include "tests/support/lobe_configurations.h"

using namespace fsdiff;
using namespace fsdiff::diffraction;

namespace {

constexpr double kLambda = 500e-9, kSigma = 25 * kLambda;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Median over `reps` runs of f, in seconds.
double time_median(int reps, const std::function<void()>& f) {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
        const auto start = std::chrono::steady_clock::now();
        f();
        t.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return median(t);
}

// One way of evaluating the field; target != 0 pins the SIMD dispatch.
struct Method {
    std::string name;
    std::int64_t target = 0;
    std::function<void()> run;
};

// Median seconds per method. The methods take turns within each
// repetition, so a change in the machine's load (it is shared and
// virtualised) shifts all of them alike and the ratios stay meaningful.
std::vector<double> time_interleaved(int reps, const std::vector<Method>& methods) {
    std::vector<std::vector<double>> t(methods.size());
    for (int r = -1; r < reps; ++r)  // r = -1: warm-up (caches, dispatch), not timed
        for (std::size_t m = 0; m < methods.size(); ++m) {
            hwy::SetSupportedTargetsForTest(methods[m].target);
            const auto start = std::chrono::steady_clock::now();
            methods[m].run();
            const auto stop = std::chrono::steady_clock::now();
            if (r >= 0)
                t[m].push_back(std::chrono::duration<double>(stop - start).count());
        }
    hwy::SetSupportedTargetsForTest(0);
    std::vector<double> out;
    for (const auto& v : t)
        out.push_back(median(v));
    return out;
}

// n edges as a footprint produces them: midpoints uniform in the footprint
// (R_f = 3 sigma, so |k v| up to ~470 rad), lengths 0.1..1 sigma, amplitudes
// of the Gaussian beam at the ends, mask lengths up to 4 |e|, and 4 faces'
// worth of depth gradients. The kernel has no data-dependent branch; the
// scalar loop's |zeta_x| < 2 series branch is taken as in a real lobe.
std::vector<EdgePiece> random_edges(std::size_t n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const glm::dvec2 slopes[4] = {{0.0, 0.0}, {0.3, -0.5}, {-1.2, 0.4}, {0.0, 1.7}};
    auto phi = [](glm::dvec2 q) {
        return std::exp(-glm::dot(q, q) / (4 * kSigma * kSigma)) /
               std::sqrt(2 * M_PI * kSigma * kSigma);
    };
    std::vector<EdgePiece> out(n);
    for (std::size_t j = 0; j < n; ++j) {
        EdgePiece& e = out[j];
        const double r = 3 * kSigma * std::sqrt(uni(rng)), a = 2 * M_PI * uni(rng);
        e.v = r * glm::dvec2(std::cos(a), std::sin(a));
        const double len = kSigma * (0.1 + 0.9 * uni(rng)), b = 2 * M_PI * uni(rng);
        e.e = len * glm::dvec2(std::cos(b), std::sin(b));
        e.a = phi(e.v - 0.5 * e.e);
        e.b = phi(e.v + 0.5 * e.e);
        e.mask_length = len * (1 + 3 * uni(rng));
        e.g = slopes[j % 4];
        e.z = glm::dot(e.g, e.v) + 0.2 * kSigma;
    }
    return out;
}

// Directions uniform on the disc |xi| < 0.3, where the lobe's energy is.
std::vector<glm::dvec2> random_directions(std::size_t n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<glm::dvec2> out(n);
    for (glm::dvec2& xi : out) {
        const double r = 0.3 * std::sqrt(uni(rng)), a = 2 * M_PI * uni(rng);
        xi = r * glm::dvec2(std::cos(a), std::sin(a));
    }
    return out;
}

// The beam of the lobe tests: along +z, lambda = 500 nm, sigma = 25 lambda.
Beam bench_beam() {
    return test::lobe_test_beam(25);
}

}  // namespace

int main(int argc, char** argv) {
    const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
    std::mt19937_64 rng(7);
    cdouble sink = 0.0;  // every result goes in here and is printed: nothing is dead code

    hwy::SetSupportedTargetsForTest(0);
    const std::string chosen = LobeSimd::target_name();
    const std::int64_t cpu = hwy::SupportedTargets();
    std::vector<std::int64_t> targets;  // compiled and runnable, best first
    for (std::int64_t t : LobeSimd::compiled_targets())
        if (t & cpu)
            targets.push_back(t);

    std::printf("## Field evaluation, ns per edge per direction (median of %d)\n\n", reps);
    std::printf("SIMD default target: %s (%zu float lanes).\n\n", chosen.c_str(),
                LobeSimd::lanes());
    std::printf("| edges | double `lobe_field` | float scalar loop |");
    for (std::int64_t t : targets)
        std::printf(" SIMD %s |", hwy::TargetName(t));
    std::printf(" scalar loop / SIMD %s |\n|---|---|---|", chosen.c_str());
    for (std::size_t i = 0; i <= targets.size(); ++i)
        std::printf("---|");
    std::printf("\n");
    for (std::size_t n : {8, 32, 128, 512}) {
        Aperture ap;
        ap.k = bench_beam().k();
        ap.edges = random_edges(n, rng);
        const LobeSimd simd(ap.edges, ap.k);
        // About 2^19 edge evaluations per repetition.
        const std::vector<glm::dvec2> dirs = random_directions((1u << 19) / n, rng);
        std::vector<Method> methods;
        methods.push_back({"double", 0, [&] {
                               for (const glm::dvec2& xi : dirs)
                                   sink += lobe_field(ap, xi);
                           }});
        methods.push_back({"scalar", 0, [&] {
                               for (const glm::dvec2& xi : dirs)
                                   sink += simd.field_scalar(xi);
                           }});
        for (std::int64_t t : targets)
            methods.push_back({hwy::TargetName(t), t, [&] {
                                   for (const glm::dvec2& xi : dirs)
                                       sink += simd.field(xi);
                               }});
        const std::vector<double> t = time_interleaved(reps, methods);
        const double per = 1e9 / (static_cast<double>(n) * static_cast<double>(dirs.size()));
        std::printf("| %zu |", n);
        for (double seconds : t)
            std::printf(" %.2f |", per * seconds);
        std::printf(" %.1fx |\n", t[1] / t[2]);  // methods[2]: the best target
    }

    std::printf("\n## build_aperture, median of %d (sigma = 25 lambda, R_f = 3 sigma)\n\n", reps);
    std::printf("| obstacle | triangles given | pieces kept | edges | time, us |\n");
    std::printf("|---|---|---|---|---|\n");
    struct Case {
        std::string name;
        std::vector<FootprintTriangle> tris;
    };
    std::vector<Case> cases;
    for (int n : {1, 2, 4, 8, 16, 32})
        // A 4 sigma square plate over most of the footprint, its corner near the centre.
        cases.push_back(
            {"plate, " + std::to_string(n) + "x" + std::to_string(n) + " grid",
             test::facing_grid(n, -0.5 * kSigma, 3.5 * kSigma, -0.7 * kSigma, 3.3 * kSigma)});
    // A 1 m wall whose edge passes through the beam: a footprint 75 um wide
    // on triangles 1 m long (the splits down to the footprint's size).
    cases.push_back({"1 m wall, 2 triangles", test::facing_grid(1, 0.0, 1.0, -0.5, 0.5)});
    // The same wall as 2048 triangles of 3 cm: all but two culled by distance.
    cases.push_back({"1 m wall, 32x32 grid", test::facing_grid(32, 0.0, 1.0, -0.5, 0.5)});
    for (const Case& c : cases) {
        Aperture ap;
        const double t = time_median(reps, [&] {
            for (int i = 0; i < 20; ++i) {
                ap = build_aperture(c.tris, bench_beam());
                sink += ap.psi0;
            }
        });
        std::printf("| %s | %zu | %zu | %zu | %.1f |\n", c.name.c_str(), c.tris.size(),
                    ap.triangles.size(), ap.edges.size(), 1e6 * t / 20);
    }

    // The footprint query (geometry/footprint_query.h) at 3.5 GHz (lambda =
    // 8.6 cm, sigma = 25 lambda = 2.1 m, R_f = 6.4 m, capsule half-length
    // 3 R_f) on a 40 m x 40 m wall of 64 x 64 quads (8192 triangles):
    // footprints inside the wall (no candidate edge: the skip) and at its edge.
    std::printf("\n## Footprint query, median of %d (40 m wall, 8192 triangles, R_f = 6.4 m)\n\n",
                reps);
    std::printf("| where | lobe | triangles gathered | time, us |\n|---|---|---|---|\n");
    Mesh wall;
    wall.name = "wall";
    const int n = 64;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            wall.positions.push_back(vec3(40.0f * i / n - 20.0f, 40.0f * j / n - 20.0f, 0.0f));
    auto id = [&](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            wall.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            wall.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    const std::vector<Mesh> meshes = {wall};
    EmbreeScene scene;
    scene.build(meshes);
    const FootprintQuery query(scene, meshes, {true});
    const double rf = 3 * 25 * 0.0857;
    struct Where {
        const char* name;
        glm::dvec3 centre;
    };
    for (const Where& w : {Where{"inside the wall (skipped)", {0.0, 0.0, 0.0}},
                           Where{"4 m from its edge", {16.0, 0.0, 0.0}}}) {
        std::uniform_real_distribution<double> jitter(-1.0, 1.0);
        std::vector<glm::dvec3> points(1000);
        for (auto& q : points)
            q = w.centre + glm::dvec3(jitter(rng), jitter(rng), 0.0);
        FootprintGather g;
        bool lobe = false;
        const double t = time_median(reps, [&] {
            for (const glm::dvec3& q : points) {
                lobe = query.gather(q, {0, 0, 1}, rf, kFootprintDepthRadii * rf, g);
                sink += double(g.triangles.size());
            }
        });
        std::printf("| %s | %s | %zu | %.2f |\n", w.name, lobe ? "yes" : "no", g.triangles.size(),
                    1e6 * t / double(points.size()));
    }
    std::printf("\n(checksum %g)\n", std::abs(sink));
    return 0;
}
