// fsdiff_bench: how fast the path tracer traces rays, against Embree's raw
// incoherent rtcIntersect1 rate on the same scene, at 1 and 2 threads.
//
//   fsdiff_bench SCENE.gltf [--spp N] [--resolution WxH] [--rays N]
//
// Raw rays: origins uniform in the scene's bounding box, directions uniform
// on the sphere (incoherent, like secondary rays), generated before timing.
// The path tracer's rate counts every ray it traces (camera, bounce, shadow).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "fsdiff/render.h"
#include "fsdiff/scene.h"
#include "render/scene_data.h"

using namespace fsdiff;

namespace {

double raw_rays_per_second(const detail::SceneData& scene, int threads, std::size_t count) {
    std::vector<vec3> origins(count), dirs(count);
    Rng rng(7, 0);
    for (std::size_t i = 0; i < count; ++i) {
        const vec3 u(rng.uniform(), rng.uniform(), rng.uniform());
        origins[i] = scene.bounds_min + u * (scene.bounds_max - scene.bounds_min);
        dirs[i] = square_to_uniform_sphere(vec2(rng.uniform(), rng.uniform()));
    }
    std::vector<unsigned> hits(count);
    tbb::task_arena arena(threads);
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                  hits[i] = scene.bvh.intersect(origins[i], dirs[i]).mesh;
                          });
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t valid = 0;
    for (unsigned h : hits)
        valid += h != kNoMesh;
    std::fprintf(stderr, "  raw: %zu rays, %.1f %% hit\n", count,
                 100.0 * static_cast<double>(valid) / static_cast<double>(count));
    return static_cast<double>(count) / s;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr,
                     "usage: fsdiff_bench SCENE.gltf [--spp N] [--resolution WxH] [--rays N]\n");
        return 2;
    }
    const std::string path = argv[1];
    int spp = 16, width = 256, height = 256;
    std::size_t rays = 4000000;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--spp"))
            spp = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--rays"))
            rays = static_cast<std::size_t>(std::atoll(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--resolution"))
            std::sscanf(argv[i + 1], "%dx%d", &width, &height);
        else {
            std::fprintf(stderr, "unknown option %s\n", argv[i]);
            return 2;
        }
    }
    const auto scene = load_scene(path);
    std::printf("| scene | threads | samples/s | PT rays/s | raw Embree rays/s | raw / PT |\n");
    std::printf("|---|---|---|---|---|---|\n");
    double pt_rate[3] = {0, 0, 0};
    for (int threads : {1, 2}) {
        const double raw = raw_rays_per_second(scene->data(), threads, rays);
        RenderSettings s;
        s.spp = spp;
        s.width = width;
        s.height = height;
        s.threads = threads;
        RenderStats st;
        render(*scene, s, &st);
        const double sps = static_cast<double>(st.samples) / st.render_seconds;
        pt_rate[threads] = static_cast<double>(st.rays()) / st.render_seconds;
        std::printf("| %s | %d | %.3g | %.3g | %.3g | %.2f |\n", path.c_str(), threads, sps,
                    pt_rate[threads], raw, raw / pt_rate[threads]);
    }
    std::printf("\nspeed-up 1 -> 2 threads (path tracer rays/s): %.2fx\n", pt_rate[2] / pt_rate[1]);
    return 0;
}
