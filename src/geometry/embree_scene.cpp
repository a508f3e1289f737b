#include "geometry/embree_scene.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <string>

#include "fsdiff/error.h"

namespace fsdiff {

namespace {
void embree_error(void*, RTCError code, const char* message) {
    // Errors are also reported through rtcGetDeviceError where they matter;
    // this only prevents Embree from printing on its own.
    (void)code;
    (void)message;
}
}  // namespace

EmbreeScene::EmbreeScene() {
    device_ = rtcNewDevice(nullptr);
    if (!device_)
        throw Error(Error::Kind::Runtime, "Embree: cannot create a device");
    rtcSetDeviceErrorFunction(device_, embree_error, nullptr);
}

EmbreeScene::~EmbreeScene() {
    if (scene_)
        rtcReleaseScene(scene_);
    if (device_)
        rtcReleaseDevice(device_);
}

void EmbreeScene::build(const std::vector<Mesh>& meshes) {
    if (scene_)
        rtcReleaseScene(scene_);
    scene_ = rtcNewScene(device_);
    // Robust mode: watertight traversal, so rays never slip through shared edges.
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    for (unsigned id = 0; id < meshes.size(); ++id) {
        const Mesh& mesh = meshes[id];
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Embree copies into buffers it owns (padded for its SIMD loads).
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                              mesh.positions.size()));
        auto* idx = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.triangles.size()));
        if (!v || !idx) {
            rtcReleaseGeometry(geom);
            throw Error(Error::Kind::Runtime, "Embree: out of memory for mesh " + mesh.name);
        }
        std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(vec3));
        std::memcpy(idx, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(scene_, geom, id);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene_);
    const RTCError err = rtcGetDeviceError(device_);
    if (err != RTC_ERROR_NONE)
        throw Error(Error::Kind::Runtime, "Embree: BVH build failed (error " +
                                              std::to_string(static_cast<int>(err)) + ")");
}

namespace {
void fill_ray(RTCRay& ray, const vec3& o, const vec3& d, float tfar) {
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = 0.0f;
    ray.tfar = tfar;
    ray.time = 0.0f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
}
}  // namespace

// Embree requires finite rays with coordinates below ~1.8e18 (it asserts
// otherwise); such a ray can only come from a degenerate transform or a
// NaN, and is treated as hitting nothing / as blocked.
static bool valid_ray(const vec3& o, const vec3& d) {
    constexpr float kLimit = 1e18f;
    return glm::all(glm::lessThan(glm::abs(o), vec3(kLimit))) &&
           glm::all(glm::lessThan(glm::abs(d), vec3(kLimit))) && glm::dot(d, d) > 0.0f;
}

RayHit EmbreeScene::intersect(const vec3& o, const vec3& d, float tfar) const {
    if (!valid_ray(o, d))
        return RayHit{};
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    fill_ray(rh.ray, o, d, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rh);
    RayHit hit;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
        hit.t = rh.ray.tfar;
        hit.mesh = rh.hit.geomID;
        hit.triangle = rh.hit.primID;
        hit.b1 = rh.hit.u;
        hit.b2 = rh.hit.v;
    }
    return hit;
}

bool EmbreeScene::occluded(const vec3& o, const vec3& d, float tfar) const {
    if (!valid_ray(o, d))
        return true;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    fill_ray(ray, o, d, tfar);
    rtcOccluded1(scene_, &context, &ray);
    // Embree sets tfar to -inf when the ray is occluded.
    return ray.tfar < 0.0f;
}

}  // namespace fsdiff
