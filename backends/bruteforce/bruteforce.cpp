#include "backends/bruteforce/bruteforce.h"

#include <stdexcept>
#include <string>

#include "core/flake.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"
#include "core/sphere_test_2005.h"

namespace sphereflake {

template <Arithmetic A>
std::uint64_t BruteForce<A>::estimate_bytes(int level) {
    return flake_sphere_count(level) * (sizeof(Vec) + sizeof(Real));
}

template <Arithmetic A>
ShadowRule BruteForce<A>::shadow_rule() const {
    return A == Arithmetic::kDouble2005 ? ShadowRule::kOffset2005
                                        : ShadowRule::kIgnoreOwnSphere;
}

template <Arithmetic A>
BuildStats BruteForce<A>::build_structure(const FlakeLayout& layout) {
    const int level = layout.level();
    if (level > kBruteForceMaxLevel)
        throw std::invalid_argument("bruteforce takes levels 1 to " +
                                    std::to_string(kBruteForceMaxLevel));
    const std::uint64_t count = layout.sphere_count();
    centers_.resize(count);
    radii_.resize(count);
    generate_flake(layout, [&](const FlakeNode& n) {
        centers_[n.index] = Vec(n.center);
        radii_[n.index] = static_cast<Real>(n.radius);
    });
    return {0, centers_.capacity() * sizeof(Vec) + radii_.capacity() * sizeof(Real), count,
            count};
}

// Tests every sphere in id order and keeps the first of the nearest (strict <), which is
// the tie rule of a depth-first walk.
template <Arithmetic A>
template <bool AnyHit>
std::uint32_t BruteForce<A>::closest_sphere(const Ray& ray, Hit* hit) const {
    const auto count = static_cast<std::uint32_t>(centers_.size());
    std::uint32_t found = kNoStoredSphere;
    if constexpr (A == Arithmetic::kRobustFloat) {
        const FloatRay fray = to_float_ray(ray, kFlakeSceneBall);
        if (!fray.traceable) return kNoStoredSphere;
        float closest = fray.tfar;
        for (std::uint32_t i = 0; i < count; ++i) {
            if (i == fray.ignore_sphere) continue;
            const float t = sphere_hit(project_center(fray.origin, fray.direction, centers_[i]),
                                       radii_[i], fray.tnear, closest);
            if (t < closest) {
                closest = t;
                found = i;
                if constexpr (AnyHit) return found;
            }
        }
        if (hit && found != kNoStoredSphere)
            *hit = to_double_hit(ray, fray, closest, centers_[found], radii_[found], found);
    } else {
        if (!ray_is_traceable(ray)) return kNoStoredSphere;
        double closest = ray.tfar;
        for (std::uint32_t i = 0; i < count; ++i) {
            if (i == ray.ignore_sphere) continue;
            const double t = sphere_hit_2005(
                sphere_roots_2005(ray.origin, ray.direction, centers_[i], radii_[i]),
                ray.tnear);
            if (t < closest) {
                closest = t;
                found = i;
                if constexpr (AnyHit) return found;
            }
        }
        if (hit && found != kNoStoredSphere)
            *hit = hit_2005(ray, closest, centers_[found], radii_[found], found);
    }
    return found;
}

template <Arithmetic A>
void BruteForce<A>::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        hits[k] = Hit{};
        closest_sphere<false>(rays[k], &hits[k]);
    }
}

template <Arithmetic A>
void BruteForce<A>::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    for (std::size_t k = 0; k < rays.size(); ++k)
        blocked[k] = closest_sphere<true>(rays[k], nullptr) != kNoStoredSphere;
}

template class BruteForce<Arithmetic::kRobustFloat>;
template class BruteForce<Arithmetic::kDouble2005>;

}  // namespace sphereflake
