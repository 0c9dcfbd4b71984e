#pragma once
// The classic sphereflake generator (SCENE.md, "Generation"). Nodes are produced in
// depth-first pre-order and handed to a sink together with their final array index, so a
// backend writes its own layout in place: no copy of the whole flake ever exists.

#include <array>
#include <cstdint>
#include <type_traits>

#include <tbb/parallel_for.h>

#include <glm/vec3.hpp>

#include "core/placement.h"
#include "core/ray.h"

namespace sphereflake {

/// The deepest level a layout that stores its spheres could hold on a 64-bit machine;
/// memory decides the rest. Sizes the stored layouts' per-depth tables and stacks.
inline constexpr int kMaxFlakeLevel = 11;

/// The deepest level at which float centres still separate neighbouring spheres: the
/// procedural layout (which stores nothing) stops there. Measured, with the criterion, in
/// docs/layouts.md ("Float separation limit") and checked by tests/float_separation_test.cpp.
inline constexpr int kMaxProceduralLevel = 15;

/// The deepest level whose sphere count, ids and 9^level fit 64 bits: what the command line
/// accepts at all, so that each backend can name its own limit.
inline constexpr int kMaxCountableLevel = 20;

/// Spheres in a flake of `level` levels: (9^level - 1) / 8.
constexpr std::uint64_t flake_sphere_count(int level) {
    std::uint64_t count = 0;
    for (int i = 0; i < level; ++i) count = count * 9 + 1;
    return count;
}

// Every id of every level a stored layout can hold fits its 32 bits, below its sentinel.
static_assert(flake_sphere_count(kMaxFlakeLevel) - 1 < kNoStoredSphere);
static_assert(kMaxFlakeLevel <= kMaxProceduralLevel &&
              kMaxProceduralLevel <= kMaxCountableLevel);

/// One sphere of the flake as the generator hands it to a sink.
struct FlakeNode {
    glm::dvec3 center;    ///< exact 2005 double centre
    double radius;        ///< exact 2005 double radius (the same for every node of a depth)
    std::uint64_t index;  ///< depth-first pre-order position: the sphere id
    int depth;            ///< 0 for the root
    /// Breadth-first position (root 0, its children 1-9, theirs 10-90, ...): where a layout
    /// that stores families level by level puts the node, with no division to find it.
    std::uint64_t breadth_index;
};

/// The parameters of every node at one depth of a flake of a given level.
struct FlakeDepth {
    double radius;  ///< sphere radius at this depth
    /// How far a node of this depth sits from its parent's centre (0 for the root), as the
    /// placement rule computes it: 2005 adds the two radii, SPD takes 4r/3 as r (1 + 1/3).
    double distance;
    int height;                  ///< levels in a subtree rooted here (leaves: 1)
    std::uint64_t subtree_size;  ///< (9^height - 1) / 8: slots to the next subtree
    std::uint64_t skip_2005;     ///< the 2005 program's skip (one short for inner nodes)
};

/// Per-depth table of a flake: radius, distance, height, exact skip and 2005 skip, and
/// the rule that places it. The root is at the origin for both rules.
class FlakeLayout {
  public:
    /// `level` from 1 to kMaxProceduralLevel (std::invalid_argument otherwise).
    explicit FlakeLayout(int level, Placement placement = Placement::k2005);
    int level() const { return level_; }
    Placement placement() const { return placement_; }
    /// The root's axis: normalize(0.25, 1, -0.5) for 2005, +Z for SPD.
    glm::dvec3 root_axis() const;
    std::uint64_t sphere_count() const { return depths_[0].subtree_size; }
    const FlakeDepth& depth(int d) const { return depths_[static_cast<std::size_t>(d)]; }

  private:
    int level_;
    Placement placement_;
    std::array<FlakeDepth, kMaxProceduralLevel> depths_{};
};

namespace detail {
struct ChildPlacement {
    glm::dvec3 center;
    glm::dvec3 axis;
};
/// The 9 children of a node, in array order, `distance` from it (for 2005: 6 on the lower
/// ring, then 3 on the upper; for SPD: its 9 directions in order).
std::array<ChildPlacement, 9> place_children(Placement rule, const glm::dvec3& center,
                                             const glm::dvec3& axis, double distance);
}  // namespace detail

/// The root's axis, normalize(0.25, 1, -0.5).
glm::dvec3 flake_root_axis();

/// Generates every node of a `level` flake and calls `sink(const FlakeNode&)` once per node,
/// from several threads at once: subtrees are independent and their array positions are
/// known in advance, so the sink may write slot `node.index` without locking. The nodes are
/// bit-identical to a serial run whatever the thread count.
template <typename Sink>
void generate_flake(const FlakeLayout& layout, Sink&& sink);

// ---------------------------------------------------------------------------------------
// Implementation

namespace detail {

template <typename Sink>
struct FlakeWalker {
    const FlakeLayout& layout;
    Sink& sink;

    // Subtrees larger than this are generated as parallel tasks, smaller ones serially.
    static constexpr std::uint64_t kParallelSubtree = 8000;

    void emit(const glm::dvec3& center, const glm::dvec3& axis, std::uint64_t index, int depth,
              std::uint64_t breadth_index) const {
        const FlakeDepth& here = layout.depth(depth);
        sink(FlakeNode{center, here.radius, index, depth, breadth_index});
        if (here.height == 1) return;

        const FlakeDepth& below = layout.depth(depth + 1);
        const auto children = place_children(layout.placement(), center, axis, below.distance);
        if (below.subtree_size < kParallelSubtree) {
            for (int i = 0; i < 9; ++i) emit_child(children, index, depth, breadth_index, i);
            return;
        }
        tbb::parallel_for(0, 9,
                          [&](int i) { emit_child(children, index, depth, breadth_index, i); });
    }

    void emit_child(const std::array<ChildPlacement, 9>& children, std::uint64_t parent_index,
                    int parent_depth, std::uint64_t parent_breadth_index, int i) const {
        const std::uint64_t stride = layout.depth(parent_depth + 1).subtree_size;
        const auto& child = children[static_cast<std::size_t>(i)];
        const auto n = static_cast<std::uint64_t>(i);
        emit(child.center, child.axis, parent_index + 1 + n * stride, parent_depth + 1,
             9 * parent_breadth_index + 1 + n);
    }
};

}  // namespace detail

template <typename Sink>
void generate_flake(const FlakeLayout& layout, Sink&& sink) {
    detail::FlakeWalker<std::remove_reference_t<Sink>> walker{layout, sink};
    walker.emit(glm::dvec3(0.0), layout.root_axis(), 0, 0, 0);
}

}  // namespace sphereflake
