#include "backends/embree/embree_api.h"

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "core/ray.h"
#include "core/sphere_test.h"

namespace sphereflake {

std::string embree_version() {
    return RTC_VERSION_STRING;
}

namespace {

// The sphere a shadow ray leaves travels in the ray's id field, which every query path
// (single rays, packets, streams) carries per ray.

struct UserGeometry {
    const glm::vec4* spheres;
};

/// Embree's context with a place for the callbacks to count their sphere tests: every query
/// passes one, with `sphere_tests` null except in count_sphere_tests(), so the timed walk pays
/// one predictable branch per callback.
struct CountingContext {
    RTCIntersectContext context;  // first, so Embree's pointer to it is one to this
    std::uint64_t* sphere_tests;
};

void count_test(const RTCIntersectContext* context) {
    if (std::uint64_t* tests = reinterpret_cast<const CountingContext*>(context)->sphere_tests)
        ++*tests;
}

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

/// The shared robust test of sphere `prim` against lane i of a ray packet of size N; a hit
/// exactly at tfar counts too, so that the caller can break ties by id.
float user_hit(const void* user, unsigned prim, RTCRayN* ray, unsigned N, unsigned i) {
    const glm::vec4& s = static_cast<const UserGeometry*>(user)->spheres[prim];
    const glm::vec3 origin(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i),
                           RTCRayN_org_z(ray, N, i));
    const glm::vec3 dir(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i),
                        RTCRayN_dir_z(ray, N, i));
    return sphere_hit(project_center(origin, dir, glm::vec3(s)), s.w, RTCRayN_tnear(ray, N, i),
                      std::nextafter(RTCRayN_tfar(ray, N, i), INFINITY));
}

void user_intersect(const RTCIntersectFunctionNArguments* args) {
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (!args->valid[i] || args->primID == RTCRayN_id(ray, args->N, i)) continue;
        count_test(args->context);
        const float t = user_hit(args->geometryUserPtr, args->primID, ray, args->N, i);
        float& tfar = RTCRayN_tfar(ray, args->N, i);
        // Nearest first, then the lowest id, as a depth-first walk in id order decides.
        const bool nearer = t < tfar;
        const bool tie = t == tfar &&
                         RTCHitN_geomID(hit, args->N, i) != RTC_INVALID_GEOMETRY_ID &&
                         args->primID < RTCHitN_primID(hit, args->N, i);
        if (!nearer && !tie) continue;
        tfar = t;
        RTCHitN_primID(hit, args->N, i) = args->primID;
        RTCHitN_geomID(hit, args->N, i) = args->geomID;
        RTCHitN_instID(hit, args->N, i, 0) = RTC_INVALID_GEOMETRY_ID;
        RTCHitN_Ng_x(hit, args->N, i) = RTCHitN_Ng_y(hit, args->N, i) =
            RTCHitN_Ng_z(hit, args->N, i) = 0;  // the normal comes from to_double_hit
        RTCHitN_u(hit, args->N, i) = RTCHitN_v(hit, args->N, i) = 0;
    }
}

void user_occluded(const RTCOccludedFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (!args->valid[i] || args->primID == RTCRayN_id(args->ray, args->N, i)) continue;
        count_test(args->context);
        const float t = user_hit(args->geometryUserPtr, args->primID, args->ray, args->N, i);
        float& tfar = RTCRayN_tfar(args->ray, args->N, i);
        if (t < tfar) tfar = -INFINITY;  // Embree's mark for "occluded"
    }
}

// Built-in spheres: a filter rejects the sphere a shadow ray leaves.
void skip_ignored_sphere(const RTCFilterFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i)
        if (args->valid[i] &&
            RTCHitN_primID(args->hit, args->N, i) == RTCRayN_id(args->ray, args->N, i))
            args->valid[i] = 0;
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
    ray.id = r.ignore_sphere;
    return ray;
}

}  // namespace

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    UserGeometry user{};
    std::string error;
    std::atomic<std::int64_t> bytes{0};
    EmbreeOptions::Path path = EmbreeOptions::Path::kPacket8;

    void check() const {
        if (!error.empty()) throw EmbreeError("Embree: " + error);
    }
};

EmbreeScene::EmbreeScene(EmbreeGeometry geometry, const EmbreeOptions& options,
                         std::span<const glm::vec4> spheres)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = options.path;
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

namespace {

CountingContext coherent_context(std::uint64_t* sphere_tests) {
    CountingContext counting{{}, sphere_tests};
    rtcInitIntersectContext(&counting.context);
    counting.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // tiles of neighbouring rays
    return counting;
}

RTCRayHit to_rtc_rayhit(const FloatRay& r) {
    RTCRayHit rh{};
    rh.ray = to_rtc(r);
    rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

EmbreeAnswer answer(const RTCRayHit& rh) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {kNoStoredSphere, INFINITY};
    return {rh.hit.primID, rh.ray.tfar};
}

/// Lane l of a packet gets `r`; its hit starts as "none".
template <int N>
void set_lane(RTCRayNt<N>& p, const RTCRay& r, std::size_t l) {
    p.org_x[l] = r.org_x, p.org_y[l] = r.org_y, p.org_z[l] = r.org_z, p.tnear[l] = r.tnear;
    p.dir_x[l] = r.dir_x, p.dir_y[l] = r.dir_y, p.dir_z[l] = r.dir_z, p.time[l] = r.time;
    p.tfar[l] = r.tfar, p.mask[l] = r.mask, p.id[l] = r.id, p.flags[l] = r.flags;
}

/// Packets of N rays (rtcIntersect4/8/16 or rtcOccluded4/8/16), lanes past the end invalid.
template <int N, typename Intersect>
void intersect_packets(std::span<const FloatRay> rays, std::span<EmbreeAnswer> out,
                       Intersect&& call) {
    for (std::size_t k0 = 0; k0 < rays.size(); k0 += N) {
        const std::size_t n = std::min<std::size_t>(N, rays.size() - k0);
        alignas(64) int valid[N];
        alignas(64) RTCRayHitNt<N> packet;
        for (std::size_t l = 0; l < N; ++l) {
            valid[l] = l < n ? -1 : 0;
            set_lane<N>(packet.ray, to_rtc(l < n ? rays[k0 + l] : rays[k0]), l);
            packet.hit.geomID[l] = packet.hit.primID[l] = packet.hit.instID[0][l] =
                RTC_INVALID_GEOMETRY_ID;
        }
        call(valid, packet);
        for (std::size_t l = 0; l < n; ++l)
            out[k0 + l] = packet.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID
                              ? EmbreeAnswer{kNoStoredSphere, INFINITY}
                              : EmbreeAnswer{packet.hit.primID[l], packet.ray.tfar[l]};
    }
}

template <int N, typename Occluded>
void occluded_packets(std::span<const FloatRay> rays, std::span<std::uint8_t> out,
                      Occluded&& call) {
    for (std::size_t k0 = 0; k0 < rays.size(); k0 += N) {
        const std::size_t n = std::min<std::size_t>(N, rays.size() - k0);
        alignas(64) int valid[N];
        alignas(64) RTCRayNt<N> packet;
        for (std::size_t l = 0; l < N; ++l) {
            valid[l] = l < n ? -1 : 0;
            set_lane<N>(packet, to_rtc(l < n ? rays[k0 + l] : rays[k0]), l);
        }
        call(valid, packet);
        for (std::size_t l = 0; l < n; ++l) out[k0 + l] = packet.tfar[l] == -INFINITY;
    }
}

}  // namespace

void EmbreeScene::intersect(std::span<const FloatRay> rays, std::span<EmbreeAnswer> out,
                            std::uint64_t* sphere_tests) const {
    CountingContext counting = coherent_context(sphere_tests);
    RTCIntersectContext& context = counting.context;
    RTCScene scene = impl_->scene;
    switch (impl_->path) {
        case EmbreeOptions::Path::kSingle:
            for (std::size_t k = 0; k < rays.size(); ++k) {
                RTCRayHit rh = to_rtc_rayhit(rays[k]);
                rtcIntersect1(scene, &context, &rh);
                out[k] = answer(rh);
            }
            break;
        case EmbreeOptions::Path::kStream: {
            std::vector<RTCRayHit> stream(rays.size());
            for (std::size_t k = 0; k < rays.size(); ++k) stream[k] = to_rtc_rayhit(rays[k]);
            rtcIntersect1M(scene, &context, stream.data(), static_cast<unsigned>(stream.size()),
                           sizeof(RTCRayHit));
            for (std::size_t k = 0; k < rays.size(); ++k) out[k] = answer(stream[k]);
            break;
        }
        case EmbreeOptions::Path::kPacket4:
            intersect_packets<4>(rays, out, [&](const int* valid, auto& p) {
                rtcIntersect4(valid, scene, &context, reinterpret_cast<RTCRayHit4*>(&p));
            });
            break;
        case EmbreeOptions::Path::kPacket8:
            intersect_packets<8>(rays, out, [&](const int* valid, auto& p) {
                rtcIntersect8(valid, scene, &context, reinterpret_cast<RTCRayHit8*>(&p));
            });
            break;
        case EmbreeOptions::Path::kPacket16:
            intersect_packets<16>(rays, out, [&](const int* valid, auto& p) {
                rtcIntersect16(valid, scene, &context, reinterpret_cast<RTCRayHit16*>(&p));
            });
            break;
    }
    impl_->check();
}

void EmbreeScene::occluded(std::span<const FloatRay> rays, std::span<std::uint8_t> out,
                           std::uint64_t* sphere_tests) const {
    CountingContext counting = coherent_context(sphere_tests);
    RTCIntersectContext& context = counting.context;
    RTCScene scene = impl_->scene;
    switch (impl_->path) {
        case EmbreeOptions::Path::kSingle:
            for (std::size_t k = 0; k < rays.size(); ++k) {
                RTCRay ray = to_rtc(rays[k]);
                rtcOccluded1(scene, &context, &ray);
                out[k] = ray.tfar == -INFINITY;
            }
            break;
        case EmbreeOptions::Path::kStream: {
            std::vector<RTCRay> stream(rays.size());
            for (std::size_t k = 0; k < rays.size(); ++k) stream[k] = to_rtc(rays[k]);
            rtcOccluded1M(scene, &context, stream.data(), static_cast<unsigned>(stream.size()),
                          sizeof(RTCRay));
            for (std::size_t k = 0; k < rays.size(); ++k) out[k] = stream[k].tfar == -INFINITY;
            break;
        }
        case EmbreeOptions::Path::kPacket4:
            occluded_packets<4>(rays, out, [&](const int* valid, auto& p) {
                rtcOccluded4(valid, scene, &context, reinterpret_cast<RTCRay4*>(&p));
            });
            break;
        case EmbreeOptions::Path::kPacket8:
            occluded_packets<8>(rays, out, [&](const int* valid, auto& p) {
                rtcOccluded8(valid, scene, &context, reinterpret_cast<RTCRay8*>(&p));
            });
            break;
        case EmbreeOptions::Path::kPacket16:
            occluded_packets<16>(rays, out, [&](const int* valid, auto& p) {
                rtcOccluded16(valid, scene, &context, reinterpret_cast<RTCRay16*>(&p));
            });
            break;
    }
    impl_->check();
}

std::uint64_t EmbreeScene::memory_bytes() const {
    return static_cast<std::uint64_t>(std::max<std::int64_t>(impl_->bytes, 0));
}

}  // namespace sphereflake
