#pragma once
// bvh4 / bvh8: the same Embree-built SAH BVH with up to N children a node, their boxes as
// SoA floats tested against one ray in N lanes; hit children are visited nearest first
// from a stack pruned by the closest hit (bvh_wide_walk.cpp, one copy per ISA).

#include <cstdint>
#include <string_view>
#include <vector>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

template <int N>
class WideBvh final : public BvhBackend<WideTree<N>> {
  public:
    WideBvh(std::string_view key, std::string_view options)
        : BvhBackend<WideTree<N>>(key, options, default_settings()) {}
    /// Embree's builder settings for this layout, unless options say otherwise.
    static BvhBuildSettings default_settings();
    static std::uint64_t estimate_bytes(int level);

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;

    std::vector<WideNode<N>> nodes_;  ///< depth-first; the root is node 0
};

extern template class WideBvh<4>;
extern template class WideBvh<8>;
using Bvh4 = WideBvh<4>;
using Bvh8 = WideBvh<8>;

}  // namespace sphereflake::bvh
