// Renders a glTF scene with libfsdiff: minimal SCENE.gltf OUT.exr
#include <fsdiff/error.h>
#include <fsdiff/image_io.h>
#include <fsdiff/render.h>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: minimal SCENE.gltf OUT.exr\n");
        return 2;
    }
    try {
        const auto scene = fsdiff::load_scene(argv[1]);
        fsdiff::RenderSettings settings;
        settings.spp = 4;
        fsdiff::RenderStats stats;
        const fsdiff::Image image = fsdiff::render(*scene, settings, &stats);
        fsdiff::write_exr(image, argv[2]);
        std::printf("%dx%d, %llu rays\n", image.width, image.height,
                    static_cast<unsigned long long>(stats.rays()));
    } catch (const fsdiff::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
