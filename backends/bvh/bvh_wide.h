#pragma once
// bvh4 / bvh8: the same Embree-built SAH BVH with up to N children a node, their boxes as
// SoA floats tested against one ray in N lanes; hit children are visited nearest first
// from a stack pruned by the closest hit.

#include <cstdint>
#include <vector>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

template <int N>
class WideBvh final : public BvhBackend<WideBvh<N>> {
  public:
    explicit WideBvh(const BvhBuildSettings& settings) : BvhBackend<WideBvh<N>>(settings) {}
    /// Embree's builder settings for this layout, unless options say otherwise.
    static BvhBuildSettings settings();
    static std::uint64_t estimate_bytes(int level);

    template <bool AnyHit, bool Count>
    void walk(const FloatRay& r, Closest& c, TraversalCounts* counts = nullptr) const;

  private:
    BuildStats build_structure(int level) override;

    std::vector<WideNode<N>> nodes_;  ///< depth-first; the root is node 0
};

extern template class WideBvh<4>;
extern template class WideBvh<8>;
extern template class BvhBackend<WideBvh<4>>;
extern template class BvhBackend<WideBvh<8>>;
using Bvh4 = WideBvh<4>;
using Bvh8 = WideBvh<8>;

}  // namespace sphereflake::bvh
