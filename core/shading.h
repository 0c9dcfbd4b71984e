#pragma once
// The 2005 shading: one diffuse term and one shadow ray toward a directional light.

#include "core/backend.h"
#include "core/ray.h"

namespace sphereflake {

/// The direction the light travels, normalize(-0.5, -0.65, 0.9).
glm::dvec3 light_direction();

/// -(n . L); the sample is dark where this is not positive.
double diffuse(const Hit& hit);

/// The shadow ray from a primary hit toward the light, started as `rule` says.
Ray shadow_ray(const Ray& primary, const Hit& hit, ShadowRule rule);

}  // namespace sphereflake
