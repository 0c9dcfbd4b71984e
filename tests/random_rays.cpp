#include "tests/random_rays.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "core/exact_math.h"
#include "core/flake.h"
#include "core/seeded_random.h"

namespace sphereflake::test {
namespace {

constexpr double kFlakeBall = 2.0;

}  // namespace

const char* to_string(RayOrigins origins) {
    switch (origins) {
        case RayOrigins::kOutside:
            return "outside";
        case RayOrigins::kInside:
            return "inside";
        case RayOrigins::kFar:
            return "far";
        case RayOrigins::kSurface:
            return "surface";
    }
    return "?";
}

std::vector<Ray> random_rays(RayOrigins origins, std::size_t count, std::uint64_t seed,
                             int level) {
    SeededRandom random(seed);
    std::vector<FlakeNode> spheres;
    if (origins == RayOrigins::kSurface) {
        spheres.resize(flake_sphere_count(level));
        generate_flake(FlakeLayout(level), [&](const FlakeNode& n) { spheres[n.index] = n; });
    }
    std::vector<Ray> rays(count);
    for (Ray& ray : rays) {
        switch (origins) {
            case RayOrigins::kOutside:
            case RayOrigins::kFar: {
                const double distance = origins == RayOrigins::kFar ? random.uniform(1e5, 3e5)
                                                                    : random.uniform(2.5, 6);
                ray.origin = random.unit_vector() * distance;
                ray.direction = normalize(random.in_ball(kFlakeBall) - ray.origin);
                break;
            }
            case RayOrigins::kInside:
                ray.origin = random.in_ball(kFlakeBall);
                ray.direction = random.unit_vector();
                break;
            case RayOrigins::kSurface: {
                const FlakeNode& s = spheres[random.below(spheres.size())];
                const glm::dvec3 normal = random.unit_vector();
                ray.origin = s.center + normal * s.radius;
                ray.direction = random.unit_vector();
                if (dot(ray.direction, normal) < 0) ray.direction = -ray.direction;
                ray.ignore_sphere = s.index;
                break;
            }
        }
        // One ray in four searches a random segment only.
        if (random.below(4) == 0) {
            ray.tnear = random.uniform(0, 1);
            ray.tfar = ray.tnear + random.uniform(0, 3);
            if (origins == RayOrigins::kFar) {
                ray.tnear += 1e5;
                ray.tfar += 3e5;
            }
        }
    }
    return rays;
}

}  // namespace sphereflake::test
