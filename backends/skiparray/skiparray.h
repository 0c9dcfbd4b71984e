#pragma once
// skiparray (the default backend): the 2005 stackless skip-array walk in float, over
// 16-byte nodes, with tight per-depth bounds and the shared robust sphere test, walked by
// packets of eight rays.

#include <array>
#include <cstdint>
#include <memory>

#include <glm/vec3.hpp>

#include "core/backend.h"
#include "core/flake.h"
#include "core/float_ray.h"
#include "core/large_array.h"

namespace sphereflake {

/// One node: 16 bytes. Every node of one depth shares radius, bound and skip (the flake is
/// a complete tree with one radius per depth), so those live in a per-depth table.
struct alignas(16) SkipNode {
    glm::vec3 center;     // 12: centre of the sphere and of its subtree's bound
    std::uint32_t depth;  //  4: row of the per-depth table (radius, bound, skip)
};
static_assert(sizeof(SkipNode) == 16);

/// What every node of one depth shares.
struct SkipDepth {
    float radius;        ///< sphere radius, rounded to nearest
    float radius_sq;     ///< radius * radius, as the sphere test computes it
    float bound_sq;      ///< squared bound radius, padded to stay conservative; 0 for leaves
    std::uint32_t skip;  ///< slots to the next subtree: the exact subtree size
};

class SkipArray final : public Backend {
  public:
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;
    /// The ISA this walk was compiled for (not dispatched: the build's own flags).
    std::string isa() const override;

  private:
    BuildStats build_structure(int level) override;
    /// Walks the array once for up to kLanes rays at a time (coherent rays share most of
    /// their walk): a subtree is skipped when every ray misses its bound. Each ray's spheres
    /// are tested with the shared scalar test, so results equal a one-ray walk's.
    template <bool AnyHit, bool Count = false>
    void walk_packet(const FloatRay* rays, int n, float* closest, std::uint32_t* found,
                     TraversalCounts* counts = nullptr) const;
    /// Converts `rays` packet by packet, walks them, and calls result(k, float ray, t, id).
    template <bool AnyHit, bool Count = false, typename Result>
    void trace_packets(std::span<const Ray> rays, Result&& result,
                       TraversalCounts* counts = nullptr) const;

    LargeArray<SkipNode> nodes_;
    std::uint64_t count_ = 0;
    std::array<SkipDepth, kMaxFlakeLevel> depths_{};
};

}  // namespace sphereflake
