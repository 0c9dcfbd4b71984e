#pragma once
// The 2005 textbook ray-sphere test in double (SCENE.md), generalised from t > 0 to t > tnear
// so that it also serves rays with a segment; with tnear = 0 it is the 2005 test to the bit.

#include "core/exact_math.h"
#include "core/ray.h"

namespace sphereflake {

/// Both roots of the textbook quadratic; `valid` is false where the discriminant is negative.
struct Roots2005 {
    double t1, t2;
    bool valid;
};

inline Roots2005 sphere_roots_2005(const glm::dvec3& origin, const glm::dvec3& direction,
                                   const glm::dvec3& center, double radius) {
    const glm::dvec3 v = center - origin;
    const double b = dot(direction, v);
    const double disc = b * b - dot(v, v) + radius * radius;
    if (disc < 0.0) return {kInfinity, kInfinity, false};
    const double d = std::sqrt(disc);
    return {b - d, b + d, true};
}

/// The 2005 hit distance: t1 if past tnear, else t2; infinity when both are behind tnear.
inline double sphere_hit_2005(const Roots2005& roots, double tnear) {
    if (!roots.valid || roots.t2 < tnear) return kInfinity;
    return roots.t1 > tnear ? roots.t1 : roots.t2;
}

}  // namespace sphereflake

namespace sphereflake {

/// The 2005 hit record: p = o + d t, n = (p - c) * (1 / r).
inline Hit hit_2005(const Ray& ray, double t, const glm::dvec3& center, double radius,
                    SphereId sphere) {
    const glm::dvec3 p = ray.origin + ray.direction * t;
    return Hit{t, (p - center) * (1.0 / radius), sphere};
}

}  // namespace sphereflake
