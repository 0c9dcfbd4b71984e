#pragma once
// The 2005 shading: one diffuse term and one shadow ray toward a directional light.

#include "core/backend.h"
#include "core/exact_math.h"
#include "core/ray.h"

namespace sphereflake {

/// The direction the light travels, normalize(-0.5, -0.65, 0.9).
glm::dvec3 light_direction();

/// -(n . L); the sample is dark where this is not positive.
double diffuse(const Hit& hit);
/// diffuse() with the light direction passed in: the renderer's per-sample form, inline.
inline double diffuse(const Hit& hit, const glm::dvec3& light) {
    return -dot(hit.normal, light);
}

/// The shadow ray from a primary hit toward the light, started as `rule` says.
Ray shadow_ray(const Ray& primary, const Hit& hit, ShadowRule rule);
/// shadow_ray() with the light direction passed in: the renderer's per-sample form, inline.
inline Ray shadow_ray(const Ray& primary, const Hit& hit, ShadowRule rule,
                      const glm::dvec3& light) {
    // The 2005 program's shadow-ray offset along the normal.
    constexpr double kShadowOffset2005 = 1e-12;
    const glm::dvec3 p = primary.origin + primary.direction * hit.t;
    if (rule == ShadowRule::kOffset2005) return Ray{p + hit.normal * kShadowOffset2005, -light};
    return Ray{p, -light, 0.0, kInfinity, hit.sphere};
}

}  // namespace sphereflake
