#pragma once
// What the generic BVH layouts share on the host side: the flake's spheres and an
// Embree-built tree over their boxes, and the backend around the walks of the chosen ISA.
// A layout adds its node struct (bvh_nodes.h), its flattening and its walk (a per-ISA .cpp
// over bvh_walk.h).

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <glm/common.hpp>

#include "backends/bvh/bvh_kernels.h"
#include "backends/bvh/bvh_nodes.h"
#include "backends/bvh/bvh_options.h"
#include "backends/common/layout_backend.h"
#include "backends/embree/embree_bvh_builder.h"
#include "core/backend.h"
#include "core/flake.h"
#include "core/flake_bounds.h"

namespace sphereflake::bvh {

using Radii = std::array<float, kMaxFlakeLevel>;

/// The flake's spheres in id order, their radii per depth, and Embree's tree over them.
struct BuiltFlake {
    std::vector<LeafSphere> by_id;
    Radii radius{};
    std::unique_ptr<BuiltBvh> tree;
};

/// Generates the flake of `level` levels and builds the tree (throws std::invalid_argument
/// above kMaxBvhLevel).
BuiltFlake build_flake_bvh(const FlakeLayout& layout, const BvhBuildSettings& settings);

/// The float box of a sphere, grown so that no rounding of the float walk can lose a hit
/// the shared sphere test finds (the reasoning is in bvh_build.cpp).
BuildBox conservative_box(const LeafSphere& sphere, const Radii& radius);

/// The box of nothing: every union leaves the other box as it is.
inline BuildBox empty_box() {
    return {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
}

inline BuildBox box_union(const BuildBox& a, const BuildBox& b) {
    return {glm::min(a.lower, b.lower), glm::max(a.upper, b.upper)};
}

/// The box of the spheres `ids` (a leaf the builder made the root).
inline BuildBox leaf_box(std::span<const std::uint32_t> ids, const BuiltFlake& flake) {
    BuildBox box = empty_box();
    for (const std::uint32_t id : ids)
        box = box_union(box, conservative_box(flake.by_id[id], flake.radius));
    return box;
}

/// What every bvh layout's backend shares: the walks of the chosen ISA over its `Tree`
/// (LayoutBackend, with the builder's settings as its own options) and the leaf spheres. A
/// layout's build_structure() fills the tree's arrays and points scene_ at them.
template <typename Tree>
class BvhBackend : public LayoutBackend<BvhKernels<Tree>, BvhBuildOptions> {
  protected:
    /// `defaults`: the layout's builder settings unless options say otherwise.
    BvhBackend(std::string_view key, std::string_view options, BvhBuildSettings defaults)
        : LayoutBackend<BvhKernels<Tree>, BvhBuildOptions>(
              key, options, BvhVariants<Tree>::kAll, BvhBuildOptions{defaults}) {}

    const BvhBuildSettings& build_settings() const { return this->own_.build; }
    std::uint64_t sphere_bytes() const { return spheres_.size() * sizeof(LeafSphere); }

    std::vector<LeafSphere> spheres_;  ///< in leaf order
    Radii radius_{};
};

}  // namespace sphereflake::bvh
