#pragma once
// The one conversion of a double ray into the float ray that every float backend traces, and
// of a float hit back into a double hit.
//
// A far origin is moved along the ray (in double) to just outside the scene's bounding sphere
// before it is rounded to float: rounding (148376, 1234, -223423) to float alone moves it by
// about 0.01, more than a level-5 sphere's radius. Afterwards the float arithmetic only ever
// sees coordinates of the flake's own size.

#include <cstdint>

#include <glm/vec3.hpp>

#include "core/ray.h"

namespace sphereflake {

struct FloatRay {
    glm::vec3 origin;
    glm::vec3 direction;
    float tnear;
    float tfar;
    double t_base;  ///< the double distance the origin was moved by; t = t_base + float t
    std::uint32_t ignore_sphere;
    bool traceable;  ///< false for NaN/inf rays: the backend reports a miss
};

/// The scene's bounding sphere, about the origin, used to rebase far rays.
struct SceneBall {
    double radius;
};

FloatRay to_float_ray(const Ray& ray, SceneBall scene);

/// The double hit of a float one: t is refined in double against the stored (float) sphere,
/// taking the root nearest the float estimate, so that p and the normal are as good as the
/// sphere's own coordinates.
Hit to_double_hit(const Ray& ray, const FloatRay& fray, float t, const glm::vec3& center,
                  float radius, std::uint32_t sphere);

}  // namespace sphereflake
