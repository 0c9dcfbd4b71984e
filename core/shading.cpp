#include "core/shading.h"

#include "core/exact_math.h"

namespace sphereflake {
namespace {

// The 2005 program's shadow-ray offset along the normal.
constexpr double kShadowOffset2005 = 1e-12;

}  // namespace

glm::dvec3 light_direction() {
    static const glm::dvec3 light = normalize(glm::dvec3(-0.5, -0.65, 0.9));
    return light;
}

double diffuse(const Hit& hit) {
    return -dot(hit.normal, light_direction());
}

Ray shadow_ray(const Ray& primary, const Hit& hit, ShadowRule rule) {
    const glm::dvec3 p = primary.origin + primary.direction * hit.t;
    if (rule == ShadowRule::kOffset2005)
        return Ray{p + hit.normal * kShadowOffset2005, -light_direction()};
    return Ray{p, -light_direction(), 0.0, kInfinity, hit.sphere};
}

}  // namespace sphereflake
