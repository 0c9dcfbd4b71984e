#pragma once
// The balls scene's shading (docs/scene.md, "Shading"): NFF's surfaces lit by positional
// lights, with an ambient term, a Phong highlight and a mirror reflection weighted by ks;
// and its floor, one square traced here the same way for every backend.

#include <cmath>

#include <glm/vec3.hpp>

#include "core/exact_math.h"
#include "core/ray.h"
#include "core/scene.h"

namespace sphereflake {

/// Where `ray` meets the top of `floor` (it is one-sided: seen from above only), or
/// kInfinity. Within the ray's segment.
inline double floor_t(const Ray& ray, const Floor& floor) {
    if (!(ray.direction.z < 0) || !(ray.origin.z > floor.height)) return kInfinity;
    const double t = (floor.height - ray.origin.z) / ray.direction.z;
    if (!(t > ray.tnear) || !(t < ray.tfar)) return kInfinity;
    const double x = ray.origin.x + ray.direction.x * t, y = ray.origin.y + ray.direction.y * t;
    return std::abs(x) <= floor.half && std::abs(y) <= floor.half ? t : kInfinity;
}

/// True when the point at t along `ray` (a sphere's hit) lies above the floor's plane by more
/// than rounding can move it: then floor_t(ray, floor) is not below t, so the floor is not met
/// first and its test (a division) need not run. Why: with p the exact point, p.z - h =
/// d.z (t - t*) for the exact crossing t* = (h - o.z) / d.z, so where d.z < 0 < o.z - h,
/// t* - t = (p.z - h) / |d.z|; the computed floor_t is at least t* (1 - 2 eps) and
/// 2 eps t* = 2 eps (o.z - h) / |d.z|, and the computed p.z is within 3 eps (|o.z| + |p.z|)
/// of the exact one. The margin is a thousand times their sum. Where d.z >= 0 or o.z <= h,
/// floor_t is kInfinity anyway.
inline bool above_floor(const Ray& ray, double t, const Floor& floor) {
    const double z = ray.origin.z + ray.direction.z * t;
    const double margin =
        1e-12 * (1 + std::abs(ray.origin.z) + std::abs(z) + std::abs(floor.height));
    return z - floor.height > margin;
}

/// d reflected about the unit normal n: d - 2 (d . n) n.
inline glm::dvec3 reflect(const glm::dvec3& d, const glm::dvec3& n) {
    return d - n * (2 * dot(d, n));
}

/// One light's contribution at a point whose shadow ray reached it: intensity times
/// (kd (n . L) colour + ks max(0, r . L)^shine), with r the viewing ray reflected.
inline glm::dvec3 light_term(const Surface& s, double intensity, double n_dot_l,
                             double r_dot_l) {
    const double highlight = s.ks > 0 && r_dot_l > 0 ? s.ks * std::pow(r_dot_l, s.shine) : 0;
    return (s.colour * (s.kd * n_dot_l) + glm::dvec3(highlight)) * intensity;
}

}  // namespace sphereflake
