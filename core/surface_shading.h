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
