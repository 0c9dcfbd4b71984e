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
#include <vector>

#include <glm/common.hpp>

#include "backends/bvh/bvh_kernels.h"
#include "backends/bvh/bvh_nodes.h"
#include "backends/bvh/bvh_options.h"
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
BuiltFlake build_flake_bvh(int level, const BvhBuildSettings& settings);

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

/// What every bvh layout's backend shares: the leaf spheres, the walks of the chosen ISA
/// (bvh_kernels.h) and the entry points that hand them the layout's `tree()`.
template <typename Layout, typename Tree>
class BvhBackend : public Backend {
  public:
    static constexpr int kMaxLevel = kMaxBvhLevel;
    explicit BvhBackend(const BvhOptions& options)
        : settings_(options.build),
          isa_(options.isa),
          kernels_(bvh_kernels<Tree>(options.isa)) {}

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override {
        kernels_.intersect(layout().tree(), rays, hits);
    }
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override {
        kernels_.occluded(layout().tree(), rays, blocked);
    }
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override {
        TraversalCounts counts;
        kernels_.count(layout().tree(), rays, any_hit, counts);
        return counts;
    }
    std::string isa() const override { return std::string(isa_name(isa_)); }

  protected:
    const Layout& layout() const { return static_cast<const Layout&>(*this); }
    std::uint64_t sphere_bytes() const { return spheres_.size() * sizeof(LeafSphere); }

    BvhBuildSettings settings_;
    Isa isa_;
    BvhKernels<Tree> kernels_;
    std::vector<LeafSphere> spheres_;  ///< in leaf order
    Radii radius_{};
};

}  // namespace sphereflake::bvh
