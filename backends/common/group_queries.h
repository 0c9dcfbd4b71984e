#pragma once
// The three batch queries of a layout that walks its rays a group at a time and reports
// each group's answers in FoundLanes (flake-wide, flake-procedural): closest hits written
// back as double hits, any-hit answers as bytes, and the counting pass that answers
// nothing. Written once for both. Per-ISA code.

#include <cstddef>
#include <cstdint>
#include <span>

#include "backends/common/found_lanes.h"
#include "core/backend.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// `walk.template groups<AnyHit, Count>(rays, result, counts)` walks `rays` group by group
/// and calls result(k0, ray lanes, float ray lanes, FoundLanes<W, Id>) for each.
template <int W, typename Id, typename Walk>
void intersect_groups(const Walk& walk, std::span<const Ray> rays, std::span<Hit> hits) {
    walk.template groups<false, false>(
        rays,
        [&](std::size_t k0, const RayLanes<W>& lanes, const FloatRayLanes<W>& frays,
            const FoundLanes<W, Id>& found) {
            write_double_hits<W>(lanes, frays, found, hits.data() + k0);
        },
        nullptr);
}

template <int W, typename Id, typename Walk>
void occluded_groups(const Walk& walk, std::span<const Ray> rays,
                     std::span<std::uint8_t> blocked) {
    walk.template groups<true, false>(
        rays,
        [&](std::size_t k0, const RayLanes<W>&, const FloatRayLanes<W>& frays,
            const FoundLanes<W, Id>& found) {
            for (int l = 0; l < frays.n; ++l)
                blocked[k0 + l] = found.id[l] != FoundLanes<W, Id>::kNone;
        },
        nullptr);
}

template <int W, typename Id, typename Walk>
void count_groups(const Walk& walk, std::span<const Ray> rays, bool any_hit,
                  TraversalCounts& counts) {
    counts.rays += rays.size();
    const auto nothing = [](std::size_t, const RayLanes<W>&, const FloatRayLanes<W>&,
                            const FoundLanes<W, Id>&) {};
    if (any_hit)
        walk.template groups<true, true>(rays, nothing, &counts);
    else
        walk.template groups<false, true>(rays, nothing, &counts);
}

/// The three as the functions a layout's kernel table holds; `Walk{scene}` makes the walk.
template <int W, typename Id, typename Scene, typename Walk>
struct GroupQueries {
    static void intersect(const Scene& s, std::span<const Ray> rays, std::span<Hit> hits) {
        intersect_groups<W, Id>(Walk{s}, rays, hits);
    }
    static void occluded(const Scene& s, std::span<const Ray> rays,
                         std::span<std::uint8_t> blocked) {
        occluded_groups<W, Id>(Walk{s}, rays, blocked);
    }
    static void count(const Scene& s, std::span<const Ray> rays, bool any_hit,
                      TraversalCounts& counts) {
        count_groups<W, Id>(Walk{s}, rays, any_hit, counts);
    }
};

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
