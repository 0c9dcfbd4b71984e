#pragma once
// A generic SAH BVH built by Embree's own builder (rtcBuildBVH, rtcore_builder.h), handed
// back as a neutral tree: no Embree type crosses this header, so backends/bvh/ turns the
// tree into its own node structs without including Embree.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>

#include <glm/vec3.hpp>

namespace sphereflake {

/// An axis-aligned box as the builder takes and returns it.
struct BuildBox {
    glm::vec3 lower;  // 12
    glm::vec3 upper;  // 12
};
static_assert(sizeof(BuildBox) == 24);

/// One node of the built tree, in memory the BuiltBvh owns: a header followed by, for an
/// inner node, `count` child pointers then `count` child boxes; for a leaf, `count`
/// primitive ids. Sized to its children, so a binary tree of 48 M leaves stays small.
struct BuildNode {
    std::uint32_t count;  ///< children of an inner node (2..branching), primitives of a leaf
    std::uint32_t leaf;   ///< 1 for a leaf

    std::span<const BuildNode* const> children() const {
        return {reinterpret_cast<const BuildNode* const*>(this + 1), count};
    }
    std::span<const BuildBox> bounds() const {
        return {reinterpret_cast<const BuildBox*>(reinterpret_cast<const char*>(this + 1) +
                                                  count * sizeof(BuildNode*)),
                count};
    }
    std::span<const std::uint32_t> prims() const {
        return {reinterpret_cast<const std::uint32_t*>(this + 1), count};
    }
};
static_assert(sizeof(BuildNode) == 8);

/// What the builder is asked for (RTCBuildArguments' settings of the same names).
struct BvhBuildSettings {
    unsigned branching = 2;      ///< maxBranchingFactor: 2..8 children per inner node
    unsigned max_leaf_size = 4;  ///< primitives per leaf, at most
    unsigned max_depth = 64;     ///< the walks' stacks are sized by it
    float traversal_cost = 1.0f;
    float intersection_cost = 1.0f;
};

/// The tree and the Embree device and BVH whose allocator holds it; freed together.
class BuiltBvh {
  public:
    ~BuiltBvh();
    BuiltBvh(const BuiltBvh&) = delete;
    BuiltBvh& operator=(const BuiltBvh&) = delete;

    const BuildNode& root() const { return *root_; }
    /// Bytes Embree's allocator reports for the tree (its memory monitor).
    std::uint64_t tree_bytes() const;

  private:
    friend std::unique_ptr<BuiltBvh> build_bvh_with_embree(
        std::uint64_t, const std::function<BuildBox(std::uint32_t)>&, const BvhBuildSettings&);
    BuiltBvh();
    struct Impl;
    std::unique_ptr<Impl> impl_;
    const BuildNode* root_ = nullptr;
};

/// Builds a BVH over `count` primitives whose boxes `box_of(id)` gives (called from several
/// threads); leaves name primitives by id. Runs on the calling thread's TBB arena. Throws
/// EmbreeError when Embree fails.
std::unique_ptr<BuiltBvh> build_bvh_with_embree(
    std::uint64_t count, const std::function<BuildBox(std::uint32_t)>& box_of,
    const BvhBuildSettings& settings);

}  // namespace sphereflake
