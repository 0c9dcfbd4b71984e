#pragma once
// bruteforce and bruteforce-2005: every sphere tested for every ray, in sphere-id order. The
// oracles of the conformance tests: bruteforce calls the shared robust float test, as every
// float backend does; bruteforce-2005 calls the 2005 double test, as skiparray-2005 does.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/backend.h"

namespace sphereflake {

/// The deepest level an oracle builds: level 6 already takes 66,430 tests per ray.
inline constexpr int kBruteForceMaxLevel = 5;

/// The two arithmetics an oracle can use.
enum class Arithmetic { kRobustFloat, kDouble2005 };

template <Arithmetic A>
class BruteForce final : public Backend {
  public:
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    ShadowRule shadow_rule() const override;

  private:
    using Vec = std::conditional_t<A == Arithmetic::kRobustFloat, glm::vec3, glm::dvec3>;
    using Real = std::conditional_t<A == Arithmetic::kRobustFloat, float, double>;

    BuildStats build_structure(const FlakeLayout& layout) override;
    template <bool AnyHit>
    std::uint32_t closest_sphere(const Ray& ray, Hit* hit) const;

    std::vector<Vec> centers_;
    std::vector<Real> radii_;
};

using BruteForceFloat = BruteForce<Arithmetic::kRobustFloat>;
using BruteForce2005 = BruteForce<Arithmetic::kDouble2005>;

}  // namespace sphereflake
