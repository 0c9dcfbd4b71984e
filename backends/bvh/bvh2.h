#pragma once
// bvh2: a binary SAH BVH built by Embree's builder over the spheres' boxes, walked by the
// project's code one ray at a time, nearest child first, with a stack. The control of the
// layout study: it knows nothing of the flake.

#include <cstdint>
#include <vector>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

/// The two children of an inner node, on one 64-byte line.
struct alignas(64) Bvh2Pair {
    Bvh2Node child[2];  // 64
};
static_assert(sizeof(Bvh2Pair) == 64);

class Bvh2 final : public BvhBackend<Bvh2> {
  public:
    explicit Bvh2(const BvhBuildSettings& settings) : BvhBackend(settings) {}
    /// Embree's builder settings for this layout, unless options say otherwise.
    static BvhBuildSettings settings();
    static std::uint64_t estimate_bytes(int level);

    /// One ray's walk; `c.t` starts at the ray's tfar.
    template <bool AnyHit, bool Count>
    void walk(const FloatRay& r, Closest& c, TraversalCounts* counts = nullptr) const;

  private:
    BuildStats build_structure(int level) override;

    Bvh2Node root_{};              ///< the whole tree's box
    std::vector<Bvh2Pair> pairs_;  ///< children pairs, in depth-first order
};

}  // namespace sphereflake::bvh

namespace sphereflake::bvh {
extern template class BvhBackend<Bvh2>;  // compiled in bvh2.cpp, beside the walk it inlines

}  // namespace sphereflake::bvh
