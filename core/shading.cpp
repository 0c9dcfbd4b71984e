#include "core/shading.h"

#include "core/exact_math.h"

namespace sphereflake {

glm::dvec3 light_direction() {
    static const glm::dvec3 light = normalize(glm::dvec3(-0.5, -0.65, 0.9));
    return light;
}

double diffuse(const Hit& hit) {
    return diffuse(hit, light_direction());
}

Ray shadow_ray(const Ray& primary, const Hit& hit, ShadowRule rule) {
    return shadow_ray(primary, hit, rule, light_direction());
}

}  // namespace sphereflake
