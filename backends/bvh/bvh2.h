#pragma once
// bvh2: a binary SAH BVH built by Embree's builder over the spheres' boxes, walked by the
// project's code one ray at a time, nearest child first, with a stack (bvh2_walk.cpp, one
// copy per ISA). The control of the layout study: it knows nothing of the flake.

#include <cstdint>
#include <string_view>
#include <vector>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

class Bvh2 final : public BvhBackend<Bvh2Tree> {
  public:
    Bvh2(std::string_view key, std::string_view options)
        : BvhBackend(key, options, default_settings()) {}
    /// Embree's builder settings for this layout, unless options say otherwise.
    static BvhBuildSettings default_settings();
    static std::uint64_t estimate_bytes(int level);

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;

    Bvh2Node root_{};              ///< the whole tree's box
    std::vector<Bvh2Pair> pairs_;  ///< children pairs, in depth-first order
};

}  // namespace sphereflake::bvh
