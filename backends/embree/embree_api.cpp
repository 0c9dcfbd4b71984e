#include "backends/embree/embree_api.h"

#include <atomic>
#include <cmath>
#include <string>

#include <embree3/rtcore.h>

#include "core/ray.h"
#include "core/sphere_test.h"

namespace sphereflake {
namespace {

/// The intersect context, extended with the sphere a shadow ray leaves.
struct SphereContext {
    RTCIntersectContext base;
    std::uint32_t ignore_sphere;
};

const std::uint32_t& ignored(const RTCIntersectContext* context) {
    return reinterpret_cast<const SphereContext*>(context)->ignore_sphere;
}

struct UserGeometry {
    const glm::vec4* spheres;
};

// Bounds rounded outwards, so that a float box holds the float sphere.
void user_bounds(const RTCBoundsFunctionArguments* args) {
    const glm::vec4& s =
        static_cast<const UserGeometry*>(args->geometryUserPtr)->spheres[args->primID];
    RTCBounds* b = args->bounds_o;
    b->lower_x = std::nextafter(s.x - s.w, -INFINITY);
    b->lower_y = std::nextafter(s.y - s.w, -INFINITY);
    b->lower_z = std::nextafter(s.z - s.w, -INFINITY);
    b->upper_x = std::nextafter(s.x + s.w, INFINITY);
    b->upper_y = std::nextafter(s.y + s.w, INFINITY);
    b->upper_z = std::nextafter(s.z + s.w, INFINITY);
}

/// The shared robust test on the sphere `prim`, for a ray whose segment ends at `tfar`;
/// a hit exactly at tfar counts too, so that the caller can break ties by id.
float user_hit(const RTCIntersectFunctionNArguments* args, const RTCRay& ray) {
    const glm::vec4& s =
        static_cast<const UserGeometry*>(args->geometryUserPtr)->spheres[args->primID];
    const glm::vec3 origin(ray.org_x, ray.org_y, ray.org_z),
        dir(ray.dir_x, ray.dir_y, ray.dir_z);
    return sphere_hit(project_center(origin, dir, glm::vec3(s)), s.w, ray.tnear,
                      std::nextafter(ray.tfar, INFINITY));
}

void user_intersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0] || args->primID == ignored(args->context)) return;
    RTCRayHit& rh = *reinterpret_cast<RTCRayHit*>(args->rayhit);  // N == 1: rtcIntersect1
    const float t = user_hit(args, rh.ray);
    // Nearest first, then the lowest id, as a depth-first walk in id order decides.
    const bool nearer = t < rh.ray.tfar;
    const bool tie = t == rh.ray.tfar && rh.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
                     args->primID < rh.hit.primID;
    if (!nearer && !tie) return;
    rh.ray.tfar = t;
    rh.hit.primID = args->primID;
    rh.hit.geomID = args->geomID;
    rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 0;  // the normal comes from to_double_hit
    rh.hit.u = rh.hit.v = 0;
}

void user_occluded(const RTCOccludedFunctionNArguments* args) {
    if (!args->valid[0] || args->primID == ignored(args->context)) return;
    RTCRay& ray = *reinterpret_cast<RTCRay*>(args->ray);
    RTCIntersectFunctionNArguments as_intersect{
        args->valid, args->geometryUserPtr, args->primID, args->context, nullptr,
        args->N,     args->geomID};
    const float t = user_hit(&as_intersect, ray);
    if (t < ray.tfar) ray.tfar = -INFINITY;  // Embree's mark for "occluded"
}

// Built-in spheres: a filter rejects the sphere a shadow ray leaves.
void skip_ignored_sphere(const RTCFilterFunctionNArguments* args) {
    if (RTCHitN_primID(args->hit, args->N, 0) == ignored(args->context)) args->valid[0] = 0;
}

RTCBuildQuality to_rtc(EmbreeOptions::Quality q) {
    switch (q) {
        case EmbreeOptions::Quality::kLow:
            return RTC_BUILD_QUALITY_LOW;
        case EmbreeOptions::Quality::kMedium:
            return RTC_BUILD_QUALITY_MEDIUM;
        case EmbreeOptions::Quality::kHigh:
            return RTC_BUILD_QUALITY_HIGH;
    }
    return RTC_BUILD_QUALITY_MEDIUM;
}

RTCRay to_rtc(const FloatRay& r) {
    RTCRay ray{};
    ray.org_x = r.origin.x, ray.org_y = r.origin.y, ray.org_z = r.origin.z;
    ray.dir_x = r.direction.x, ray.dir_y = r.direction.y, ray.dir_z = r.direction.z;
    ray.tnear = std::max(r.tnear, 0.0f);
    ray.tfar = r.tfar;
    ray.mask = 0xFFFFFFFFu;
    ray.time = 0;
    ray.flags = 0;
    ray.id = 0;
    return ray;
}

}  // namespace

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    UserGeometry user{};
    std::string error;
    std::atomic<std::int64_t> bytes{0};

    void check() const {
        if (!error.empty()) throw EmbreeError("Embree: " + error);
    }
};

EmbreeScene::EmbreeScene(EmbreeGeometry geometry, const EmbreeOptions& options,
                         std::span<const glm::vec4> spheres)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.device = rtcNewDevice(nullptr);
    if (!m.device) throw EmbreeError("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(
        m.device,
        [](void* user, RTCError, const char* message) {
            static_cast<Impl*>(user)->error = message ? message : "unknown error";
        },
        &m);
    rtcSetDeviceMemoryMonitorFunction(
        m.device,
        [](void* user, ssize_t bytes, bool) {
            static_cast<Impl*>(user)->bytes += bytes;
            return true;
        },
        &m);

    m.scene = rtcNewScene(m.device);
    rtcSetSceneBuildQuality(m.scene, to_rtc(options.quality));
    rtcSetSceneFlags(m.scene,
                     (options.compact ? RTC_SCENE_FLAG_COMPACT : RTC_SCENE_FLAG_NONE) |
                         (options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE));

    RTCGeometry g;
    if (geometry == EmbreeGeometry::kUser) {
        g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
        m.user.spheres = spheres.data();
        rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(spheres.size()));
        rtcSetGeometryUserData(g, &m.user);
        rtcSetGeometryBoundsFunction(g, user_bounds, nullptr);
        rtcSetGeometryIntersectFunction(g, user_intersect);
        rtcSetGeometryOccludedFunction(g, user_occluded);
    } else {
        g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        // Embree reads the caller's buffer in place: no copy of the spheres.
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                   spheres.data(), 0, sizeof(glm::vec4), spheres.size());
        rtcSetGeometryIntersectFilterFunction(g, skip_ignored_sphere);
        rtcSetGeometryOccludedFilterFunction(g, skip_ignored_sphere);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(m.scene);
    m.check();
}

EmbreeScene::~EmbreeScene() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

EmbreeAnswer EmbreeScene::intersect(const FloatRay& r) const {
    SphereContext context{{}, r.ignore_sphere};
    rtcInitIntersectContext(&context.base);
    RTCRayHit rh{};
    rh.ray = to_rtc(r);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {kNoSphere, INFINITY};
    return {rh.hit.primID, rh.ray.tfar};
}

bool EmbreeScene::occluded(const FloatRay& r) const {
    SphereContext context{{}, r.ignore_sphere};
    rtcInitIntersectContext(&context.base);
    RTCRay ray = to_rtc(r);
    rtcOccluded1(impl_->scene, &context.base, &ray);
    return ray.tfar == -INFINITY;
}

std::uint64_t EmbreeScene::memory_bytes() const {
    return static_cast<std::uint64_t>(std::max<std::int64_t>(impl_->bytes, 0));
}

}  // namespace sphereflake
