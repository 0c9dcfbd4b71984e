#pragma once
// The one robust float ray-sphere test that every float backend calls, so that pixel
// differences between float backends measure traversal and nothing else.
//
// The discriminant is r^2 - |f + b d|^2 (Haines, Guenther and Akenine-Moeller, "Precision
// Improvements for Ray/Sphere Intersection", Ray Tracing Gems, 2019, ch. 7): the textbook
// b^2 - (f.f - r^2) loses every bit of r^2 once r^2 < |f|^2 * 2^-23, which from the default
// eye happens at level 7 and deeper.

#include <cmath>
#include <utility>

#include <glm/vec3.hpp>

namespace sphereflake {

/// Where a ray passes a centre: the part of a sphere test that does not depend on radius, so
/// a bound test and a sphere test about the same centre share it.
struct SphereProjection {
    glm::vec3 offset;  ///< f = origin - centre
    float along;       ///< b = -f.d: distance along the ray to the closest approach
    float miss_sq;     ///< |f + b d|^2: squared distance of the closest approach
};

inline float dot3(const glm::vec3& a, const glm::vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

inline SphereProjection project_center(const glm::vec3& origin, const glm::vec3& direction,
                                       const glm::vec3& center) {
    const glm::vec3 f = origin - center;
    const float b = -dot3(f, direction);
    const glm::vec3 closest = f + b * direction;
    return {f, b, dot3(closest, closest)};
}

/// True when the ray's segment (tnear, tfar) meets the ball of squared radius `bound_sq`.
/// Conservative bounds are the caller's job (pad the radius); this only needs to agree with
/// exact arithmetic up to float rounding.
inline bool segment_meets_ball(const SphereProjection& p, float bound_sq, float tnear,
                               float tfar) {
    const float disc = bound_sq - p.miss_sq;
    if (!(disc >= 0.0f)) return false;
    const float half = std::sqrt(disc);
    return p.along - half < tfar && p.along + half > tnear;
}

/// Distance to the first crossing of the sphere surface inside (tnear, tfar), or +inf.
/// Ties between spheres are the caller's business: backends keep the lowest sphere id.
inline float sphere_hit(const SphereProjection& p, float radius, float tnear, float tfar) {
    const float r_sq = radius * radius;
    const float disc = r_sq - p.miss_sq;
    if (!(disc >= 0.0f)) return INFINITY;
    // Roots without cancellation: q is the root of larger magnitude, c / q the other.
    const float q = p.along + std::copysign(std::sqrt(disc), p.along);
    const float c = dot3(p.offset, p.offset) - r_sq;
    float t0 = c / q, t1 = q;
    if (t0 > t1) std::swap(t0, t1);
    const float t = t0 > tnear ? t0 : t1;
    return (t > tnear && t < tfar) ? t : INFINITY;
}

}  // namespace sphereflake
