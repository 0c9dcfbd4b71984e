#pragma once
// skiparray-2005: the 2005 "sphereflake100" layout and arithmetic, bit for bit.
// The complete sphere tree written depth-first into one array of 72-byte double nodes, each
// a bounding sphere of radius 2r, the leaf sphere and a skip, walked with no stack.

#include <cstdint>
#include <memory>

#include <glm/vec3.hpp>

#include "core/backend.h"

namespace sphereflake {

/// One 2005 node: 72 bytes, as in the original.
struct alignas(8) SkipNode2005 {
    glm::dvec3 bound_center;  // 24: the sphere's centre
    double bound_radius;      //  8: 2r, more than the subtree's true extent
    glm::dvec3 center;        // 24: the leaf sphere
    double radius;            //  8
    std::uint64_t skip;       //  8: slots to go on a bound miss (1 for leaves; one short of
                              //     the subtree for inner nodes, as 2005 computed it)
};
static_assert(sizeof(SkipNode2005) == 72);

class SkipArray2005 final : public Backend {
  public:
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    ShadowRule shadow_rule() const override { return ShadowRule::kOffset2005; }
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;
    template <bool AnyHit, bool Count = false>
    std::uint32_t walk(const Ray& ray, double& closest,
                       TraversalCounts* counts = nullptr) const;

    std::unique_ptr<SkipNode2005[]> nodes_;
    std::uint64_t count_ = 0;
};

}  // namespace sphereflake
