#pragma once
// Rays and hits as every backend receives and returns them: double precision, so that the
// exact 2005 backend loses nothing and float backends convert once, in one shared place.

#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

namespace sphereflake {

/// A sphere's depth-first pre-order index. 64 bits: level 12 has 35,303,692,060 spheres.
using SphereId = std::uint64_t;
inline constexpr SphereId kNoSphere = std::numeric_limits<SphereId>::max();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The ids the stored layouts keep internally: 32 bits, which every level they can hold fits
/// (level 11, the deepest, has 3,922,632,451 spheres, below 2^32 - 1), with UINT32_MAX as
/// their "no sphere". They narrow a ray's ignored id on the way in and widen their answer on
/// the way out, so their node and stack layouts stay as they were.
using StoredSphereId = std::uint32_t;
inline constexpr StoredSphereId kNoStoredSphere = std::numeric_limits<StoredSphereId>::max();

/// A public id as a stored layout's 32-bit id. kNoSphere becomes kNoStoredSphere, and so
/// does any id beyond 32 bits: no stored sphere has one, so ignoring it ignores nothing.
constexpr StoredSphereId narrow_sphere_id(SphereId id) {
    return id >= kNoStoredSphere ? kNoStoredSphere : static_cast<StoredSphereId>(id);
}
/// A stored layout's 32-bit id as a public one (kNoStoredSphere becomes kNoSphere).
constexpr SphereId widen_sphere_id(StoredSphereId id) {
    return id == kNoStoredSphere ? kNoSphere : SphereId{id};
}
static_assert(narrow_sphere_id(kNoSphere) == kNoStoredSphere &&
              widen_sphere_id(kNoStoredSphere) == kNoSphere);
static_assert(static_cast<StoredSphereId>(kNoSphere) == kNoStoredSphere,
              "plain truncation of kNoSphere gives the stored sentinel too");

/// A ray segment (tnear, tfar) along a unit direction.
struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction;  ///< unit length
    double tnear = 0;
    double tfar = kInfinity;
    SphereId ignore_sphere = kNoSphere;  ///< the sphere a shadow ray leaves, if any
};
static_assert(sizeof(Ray) == 72, "the 64-bit id takes the padding the 32-bit one left");

/// The closest hit along a ray; `sphere == kNoSphere` is a miss.
struct Hit {
    double t = kInfinity;
    glm::dvec3 normal{0.0};  ///< unit outward normal at the hit point
    SphereId sphere = kNoSphere;

    bool hit() const { return sphere != kNoSphere; }
};
static_assert(sizeof(Hit) == 40, "the 64-bit id takes the padding the 32-bit one left");

/// Rays with a NaN or infinite origin or direction, a zero direction, or a NaN segment end
/// are misses in every backend; they never reach a traversal (Embree's debug assertions
/// abort on them).
inline bool ray_is_traceable(const Ray& ray) {
    const auto finite = [](const glm::dvec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    const glm::dvec3& d = ray.direction;
    return finite(ray.origin) && finite(d) && (d.x != 0 || d.y != 0 || d.z != 0) &&
           !std::isnan(ray.tnear) && !std::isnan(ray.tfar) && ray.tnear <= ray.tfar;
}

}  // namespace sphereflake
