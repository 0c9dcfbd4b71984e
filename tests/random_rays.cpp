#include "tests/random_rays.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "core/exact_math.h"
#include "core/flake.h"
#include "core/seeded_random.h"

namespace sphereflake::test {
namespace {

constexpr double kFlakeBall = 2.0;
constexpr std::size_t kBundleSize = 16;

/// What the rays of one grazing bundle share.
struct Bundle {
    glm::dvec3 center{0.0};  ///< the sphere grazed
    double radius = 0;
    glm::dvec3 origin{0.0};  ///< the bundle's origin, 2.5 to 6 from the sphere
    glm::dvec3 direction{0.0};
    glm::dvec3 side{0.0};   ///< where on the silhouette the bundle passes, about
    double spread = 0;      ///< how far each ray's side strays from it: 1e-4 to 1
    bool parallel = false;  ///< one direction from nearby origins, or a fan from one
};

/// A unit vector perpendicular to the unit vector `v`, about `about` (perpendicular too) as
/// far as `spread` says (0: `about` itself; 1 and more: anywhere).
glm::dvec3 near_perpendicular(SeededRandom& random, const glm::dvec3& v,
                              const glm::dvec3& about, double spread) {
    glm::dvec3 u;
    do {
        u = about + random.unit_vector() * spread;
        u -= v * dot(u, v);
    } while (dot(u, u) < 1e-12);
    return normalize(u);
}

Bundle start_bundle(SeededRandom& random, const std::vector<FlakeNode>& spheres) {
    const FlakeNode& s = spheres[random.below(spheres.size())];
    Bundle b;
    b.center = s.center, b.radius = s.radius;
    b.origin = s.center + random.unit_vector() * random.uniform(2.5, 6);
    b.direction = normalize(b.center - b.origin);
    b.side = near_perpendicular(random, b.direction, glm::dvec3(0.0), 1.0);
    b.spread = std::pow(10.0, random.uniform(-4, 0));
    b.parallel = random.below(2) == 0;
    return b;
}

/// A ray of `b` passing its sphere's centre at (1 + delta) radii, |delta| from 1e-7 to 1e-2.
Ray grazing_ray(SeededRandom& random, const Bundle& b) {
    const double delta = (random.below(2) ? 1 : -1) * std::pow(10.0, random.uniform(-7, -2));
    const double pass = b.radius * (1 + delta);
    if (b.parallel) {
        // One direction for the bundle, origins where it grazes the sphere, 3 back.
        const glm::dvec3 side = near_perpendicular(random, b.direction, b.side, b.spread);
        return Ray{b.center + side * pass - b.direction * 3.0, b.direction};
    }
    const glm::dvec3 side = near_perpendicular(random, b.direction, b.side, b.spread);
    // Aimed at a point beside the centre, across the view: passes at about `pass` (the
    // sphere is small next to the distance, so the angle changes it by under 1e-2 of r).
    return Ray{b.origin, normalize(b.center + side * pass - b.origin)};
}

/// The kinds whose rays are placed from the flake's own spheres (so already at its scale).
bool picks_spheres(RayOrigins origins) {
    return origins == RayOrigins::kSurface || origins == RayOrigins::kGrazing ||
           origins == RayOrigins::kScattered;
}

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
        case RayOrigins::kGrazing:
            return "grazing";
        case RayOrigins::kScattered:
            return "scattered";
    }
    return "?";
}

std::vector<Ray> random_rays(RayOrigins origins, std::size_t count, std::uint64_t seed,
                             int level, Placement placement) {
    SeededRandom random(seed);
    std::vector<FlakeNode> spheres;
    if (picks_spheres(origins)) {
        spheres.resize(flake_sphere_count(level));
        generate_flake(FlakeLayout(level, placement),
                       [&](const FlakeNode& n) { spheres[n.index] = n; });
    }
    std::vector<Ray> rays(count);
    Bundle bundle;
    const FlakeNode* left = nullptr;  ///< the sphere a scattered bundle leaves
    glm::dvec3 around{0.0};           ///< about where on it
    for (std::size_t k = 0; k < rays.size(); ++k) {
        Ray& ray = rays[k];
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
            case RayOrigins::kGrazing:
                if (k % kBundleSize == 0) bundle = start_bundle(random, spheres);
                ray = grazing_ray(random, bundle);
                break;
            case RayOrigins::kScattered: {
                if (k % kBundleSize == 0) {
                    left = &spheres[random.below(spheres.size())];
                    around = random.unit_vector();
                }
                // Points within about a third of a radius of each other.
                const glm::dvec3 normal = normalize(around + random.unit_vector() * 0.3);
                ray.origin = left->center + normal * left->radius;
                ray.direction = random.unit_vector();
                if (dot(ray.direction, normal) < 0) ray.direction = -ray.direction;
                ray.ignore_sphere = left->index;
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
        // SPD's flake is half the 2005 one (root radius 0.5): the rays about its ball are
        // the same rays made half as large, so they meet it as often.
        if (placement == Placement::kSpd && !picks_spheres(origins)) {
            ray.origin *= 0.5;
            ray.tnear *= 0.5;
            ray.tfar *= 0.5;
        }
    }
    return rays;
}

}  // namespace sphereflake::test
