#pragma once
// Rays and hits as every backend receives and returns them: double precision, so that the
// exact 2005 backend loses nothing and float backends convert once, in one shared place.

#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

namespace sphereflake {

inline constexpr std::uint32_t kNoSphere = std::numeric_limits<std::uint32_t>::max();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A ray segment (tnear, tfar) along a unit direction.
struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction;  ///< unit length
    double tnear = 0;
    double tfar = kInfinity;
    std::uint32_t ignore_sphere = kNoSphere;  ///< the sphere a shadow ray leaves, if any
};

/// The closest hit along a ray; `sphere == kNoSphere` is a miss.
struct Hit {
    double t = kInfinity;
    glm::dvec3 normal{0.0};  ///< unit outward normal at the hit point
    std::uint32_t sphere = kNoSphere;

    bool hit() const { return sphere != kNoSphere; }
};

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
