#pragma once
// bvh2: a binary SAH BVH built by Embree's builder over the spheres' boxes, walked by the
// project's code one ray at a time, nearest child first, with a stack (bvh2_walk.cpp, one
// copy per ISA). The control of the layout study: it knows nothing of the flake.

#include <cstdint>
#include <vector>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

class Bvh2 final : public BvhBackend<Bvh2, Bvh2Tree> {
  public:
    explicit Bvh2(const BvhOptions& options) : BvhBackend(options) {}
    /// Embree's builder settings for this layout, unless options say otherwise.
    static BvhBuildSettings settings();
    static std::uint64_t estimate_bytes(int level);

    /// What the walks read.
    Bvh2Tree tree() const { return {&root_, pairs_.data(), spheres_.data(), radius_.data()}; }

  private:
    BuildStats build_structure(int level) override;

    Bvh2Node root_{};              ///< the whole tree's box
    std::vector<Bvh2Pair> pairs_;  ///< children pairs, in depth-first order
};

}  // namespace sphereflake::bvh
