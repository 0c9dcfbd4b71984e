#pragma once
// The flake generated a family at a time, for the layouts that store it: every inner node's
// 9 children placed at once in double lanes (family_lanes.h) and handed to a sink with where
// they go, instead of one node at a time through core/flake.h's generate_flake(). The same
// operations on the same values, so the same bits (tests/family_generator_test.cpp checks
// every centre at every ISA); measured in docs/scale.md, it is what makes a level-10 build
// fit the page faults' time. Per-ISA code (see simd_lanes.h).

#include <array>
#include <cstdint>

#include <tbb/parallel_for.h>

#include "backends/common/family_lanes.h"
#include "core/flake.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Where a family belongs: its parent's depth, pre-order id and breadth-first index (see
/// FlakeNode). Child j has pre-order id parent + 1 + j * step (step: the child depth's
/// subtree size) and breadth-first index 9 * parent + 1 + j.
struct FamilyPlace {
    int parent_depth;
    std::uint64_t parent_index;
    std::uint64_t parent_breadth_index;
};

/// Calls sink(const FamilyPlace&, const PlacedFamily&) once for every inner node of a
/// `layout` flake, from several threads at once (subtrees are independent: a sink may write
/// each family's slots without locking). The root, the origin, is no family's child.
template <typename Sink>
void generate_families(const FlakeLayout& layout, Sink&& sink);

namespace detail {

template <typename Sink>
struct FamilyWalker {
    // Subtrees larger than this are generated as parallel tasks, smaller ones serially (as
    // core/flake.h's walker does).
    static constexpr std::uint64_t kParallelSubtree = 8000;

    const FlakeLayout& layout;
    Sink& sink;
    sphereflake::detail::PlacementTables tables =
        sphereflake::detail::placement_tables(layout.placement());
    void visit(const glm::dvec3& center, const glm::dvec3& axis,
               const FamilyPlace& here) const {
        PlacedFamily placed;
        const int depth = here.parent_depth + 1;  // the children's
        place_family(tables, center, axis, layout.depth(depth).distance, placed,
                     [](int, Doubles, Doubles, Doubles) {});
        sink(here, static_cast<const PlacedFamily&>(placed));
        const FlakeDepth& children = layout.depth(depth);
        if (children.height == 1) return;
        const auto visit_child = [&](int j) {
            const auto n = static_cast<std::uint64_t>(j);
            visit({placed.cx[j], placed.cy[j], placed.cz[j]},
                  {placed.ax[j], placed.ay[j], placed.az[j]},
                  FamilyPlace{depth, here.parent_index + 1 + n * children.subtree_size,
                              9 * here.parent_breadth_index + 1 + n});
        };
        if (children.subtree_size < kParallelSubtree) {
            for (int j = 0; j < 9; ++j) visit_child(j);
            return;
        }
        tbb::parallel_for(0, 9, visit_child);
    }
};

}  // namespace detail

template <typename Sink>
void generate_families(const FlakeLayout& layout, Sink&& sink) {
    if (layout.level() < 2) return;
    detail::FamilyWalker<std::remove_reference_t<Sink>> walker{layout, sink};
    walker.visit(glm::dvec3(0.0), layout.root_axis(), FamilyPlace{0, 0, 0});
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
