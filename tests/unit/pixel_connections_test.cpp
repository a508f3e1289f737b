#include <catch2/catch.hpp>

#include "fsdiff/render.h"
#include "geometry/ray_offset.h"
#include "render/diffraction_vertex.h"
#include "render/edge_connection.h"
#include "render/interaction.h"
#include "render/pixel_connections.h"
#include "tests/support/scene_builder.h"

using namespace fsdiff;

TEST_CASE("pixel connections: a pixel straddling a roof's edge prepares for the ground beyond it",
          "[render][diffraction]") {
    // A black diffracting block on grey ground, lit from the left below its
    // roof, seen from straight above: the pixels over its right edge see
    // the roof and the ground in its shadow. Their ground samples must get
    // the ground's connections, not those of the roof their centre sees.
    test::SceneBuilder b;
    const int black = b.material(make_lambert(Spectrum(0.0f)));
    b.set_diffraction(black);
    b.box_solid(vec3(-2, 0, -2), vec3(2, 8, 2), black);
    b.quad(vec3(-30, 0, -30), vec3(0, 0, 60), vec3(60, 0, 0),
           b.material(make_lambert(Spectrum(0.5f))));  // normal +y
    b.orthographic_camera(vec3(3, 20, 0), vec3(0, -1, 0), vec3(0, 0, -1), 1.0f);
    b.point_light(vec3(-20, 3, 0), Spectrum(1.0f));
    b.data().defaults.diffraction.wavelength_m = 0.1;
    const auto scene = b.build();
    const detail::SceneData& s = scene->data();

    DiffractionParameters p;
    p.wavelength_m = 0.1;
    const DiffractionConfig config = resolve_diffraction(p);
    IntegratorSettings settings;
    settings.diffraction = &config;
    settings.connections = Connections::Mis;
    settings.connection_order = 2;  // the ground behind the block: over its roof or round it
    const int width = 8;
    const Camera camera(s.cameras[0], width, 1);
    const auto first_hit = [&](vec2 raster, vec3& point, vec3& ng) {
        const CameraRay ray = camera.generate(raster);
        const RayHit hit = s.bvh.intersect(ray.o, ray.d);
        REQUIRE(hit.valid());
        const Interaction it = make_interaction(s, hit);
        point = it.sp.p;
        ng = it.ng;
    };
    int straddling = 0, on_ground = 0;
    for (int x = 0; x < width; ++x) {
        RayCounters counters;
        PixelConnections pc;
        pc.prepare(s, settings, camera, glm::ivec2(x, 0), counters);
        // The pixel's left and right thirds.
        vec3 left, right, n_left, n_right;
        first_hit(vec2(static_cast<float>(x) + 0.2f, 0.5f), left, n_left);
        first_hit(vec2(static_cast<float>(x) + 0.8f, 0.5f), right, n_right);
        const bool left_roof = left.y > 7.0f, right_roof = right.y > 7.0f;
        if (left.x < 0.0f)  // (left of the block, the ground sees the light)
            continue;
        if (left_roof == right_roof && !left_roof) {
            // All ground (in the block's shadow): one preparation for all of it.
            ++on_ground;
            CHECK(pc.at(left, n_left) != nullptr);
            CHECK(pc.at(left, n_left) == pc.at(right, n_right));
        } else if (left_roof != right_roof) {
            ++straddling;
            const vec3& ground = left_roof ? right : left;
            const vec3& n_ground = left_roof ? n_right : n_left;
            EdgeConnection* at_ground = pc.at(ground, n_ground);
            REQUIRE(at_ground != nullptr);
            CHECK(at_ground != pc.at(left_roof ? left : right, left_roof ? n_left : n_right));
            // What the ground point itself would prepare.
            EdgeConnection own;
            own.prepare(s, connection_beam(settings), ground + vec3(0, 1e-3f, 0), counters, true,
                        true);
            CHECK(at_ground->size() == own.size());
        }
    }
    CHECK(straddling >= 1);
    CHECK(on_ground >= 1);
}
