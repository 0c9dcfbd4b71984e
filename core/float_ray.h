#pragma once
// The one conversion of a double ray into the float ray that every float backend traces, and
// of a float hit back into a double hit.
//
// A far origin is moved along the ray (in double) to just outside the scene's bounding sphere
// before it is rounded to float: rounding (148376, 1234, -223423) to float alone moves it by
// about 0.01, more than a level-5 sphere's radius. Afterwards the float arithmetic only ever
// sees coordinates of the flake's own size.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>

#include "core/exact_math.h"
#include "core/ray.h"

namespace sphereflake {

struct FloatRay {
    glm::vec3 origin;
    glm::vec3 direction;
    float tnear;
    float tfar;
    double t_base;  ///< the double distance the origin was moved by; t = t_base + float t
    /// The ignored sphere as the stored layouts' 32-bit id (narrow_sphere_id(): kNoSphere
    /// and ids beyond 32 bits, which no stored sphere has, become kNoStoredSphere). A layout
    /// with 64-bit ids (flake-procedural) reads Ray::ignore_sphere itself.
    StoredSphereId ignore_sphere;
    bool traceable;  ///< false for NaN/inf rays: the backend reports a miss
};

/// The scene's bounding sphere, about the origin, used to rebase far rays.
struct SceneBall {
    double radius;
};

// Both conversions are inline, and always inlined: they run once per ray next to walks of a
// few dozen nanoseconds, where a call and the spilled arguments measured several percent of a
// level-6 render (docs/experiments.md). Always inlined also means no out-of-line copy is
// emitted, so the per-ISA walks that include this header cannot share one compiled for another
// ISA.

/// How far outside the scene ball a rebased origin stays: enough that nothing lies between
/// the old and the new origin, small enough that coordinates stay of the flake's size.
inline constexpr double kRebaseMargin = 1.0;

[[gnu::always_inline]] inline FloatRay to_float_ray(const Ray& ray, SceneBall scene) {
    FloatRay out{};
    out.ignore_sphere = narrow_sphere_id(ray.ignore_sphere);
    out.traceable = ray_is_traceable(ray);
    if (!out.traceable) return out;

    // Rebase an origin far outside the scene ball to its entry point minus a margin. A ray
    // that misses the enlarged ball, or leaves it, misses the flake whatever its rounding.
    const double outside = scene.radius + kRebaseMargin;
    const double along = -dot(ray.origin, ray.direction);
    double shift = 0;
    if (dot(ray.origin, ray.origin) > outside * outside && along > 0) {
        const glm::dvec3 closest = ray.origin + ray.direction * along;
        const double disc = outside * outside - dot(closest, closest);
        if (disc > 0) shift = std::max(0.0, along - std::sqrt(disc));
    }
    out.t_base = shift;
    out.origin = glm::vec3(ray.origin + ray.direction * shift);
    out.direction = glm::vec3(ray.direction);
    out.tnear = static_cast<float>(ray.tnear - shift);
    out.tfar = static_cast<float>(ray.tfar - shift);
    return out;
}

/// The double hit of a float one: t is refined in double against the stored (float) sphere,
/// taking the root nearest the float estimate, so that p and the normal are as good as the
/// sphere's own coordinates.
[[gnu::always_inline]] inline Hit to_double_hit(const Ray& ray, const FloatRay& fray, float t,
                                                const glm::vec3& center, float radius,
                                                SphereId sphere) {
    const glm::dvec3 c(center);
    const double r = radius;
    const double estimate = fray.t_base + static_cast<double>(t);

    // Robust double roots (same form as the float test), keep the one nearest the estimate.
    const glm::dvec3 f = ray.origin - c;
    const double b = -dot(f, ray.direction);
    const glm::dvec3 closest = f + ray.direction * b;
    const double disc = r * r - dot(closest, closest);
    double refined = estimate;
    if (disc >= 0) {
        const double q = b + std::copysign(std::sqrt(disc), b);
        const double other = (dot(f, f) - r * r) / q;
        refined = std::abs(q - estimate) < std::abs(other - estimate) ? q : other;
        if (!(refined > ray.tnear && refined < ray.tfar)) refined = estimate;
    }
    const glm::dvec3 p = ray.origin + ray.direction * refined;
    return Hit{refined, (p - c) * (1.0 / r), sphere};
}

}  // namespace sphereflake
