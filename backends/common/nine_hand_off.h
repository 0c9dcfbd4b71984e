#pragma once
// The end of a packet walk taken a ray at a time: when few of a packet's rays are left at a
// node, each walks the node's subtree with the single walk (nine_single.h) from its own closest
// hit, and the packet carries on with what they found. A packet visit costs a full-width
// projection and test per child near its beam however few rays are left, where a single
// visit tests all 9 children in one register; rays that leave neighbouring points in
// scattered directions (the balls scene's reflections) share the top of their walks and then
// part (measured in docs/experiments.md, 2026-12-21). Exact: every ray makes the single walk's
// tests, and the answer does not depend on the order of visits. Per-ISA code.

#include <type_traits>

#include "backends/common/nine_single.h"
#include "backends/common/ray_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// The packet's family source, used through a pointer: flake-procedural's holds the family it
/// placed at every depth, which the handed-off walk reads at its node's depth. Sharing it is
/// safe: the walk ends before the packet goes on, it places only families deeper than its
/// node, and every entry left on the packet's stack lies at the node's depth or above (the
/// depths of a depth-first stack do not fall towards its top).
template <typename Source>
struct SharedSource {
    using Id = typename Source::Id;
    using Node = typename Source::Node;
    static constexpr int kMaxLevel = Source::kMaxLevel;
    Source* shared;

    int level() const { return shared->level(); }
    const auto& depth(int d) const { return shared->depth(d); }
    auto open(const Node& n, int d) const { return shared->open(n, d); }
    void prefetch(const Node& n) const { shared->prefetch(n); }
};

/// A source no bigger than a pointer is a view of the scene (flake-wide's): copied.
template <typename Source>
inline constexpr bool kCopiedSource = sizeof(Source) <= sizeof(void*);

template <typename Source>
using HandOffSource = std::conditional_t<kCopiedSource<Source>, Source, SharedSource<Source>>;

/// Walks each ray of `lanes` (bits of the packet `r`) through the subtree of `e`, a pending
/// entry all of them met, from its closest hit so far; `hits` and `closest` take what each
/// finds. Closest-hit walks only: any-hit packets do not split (ray_coherence.h).
template <bool Count, int W, typename Source, typename Entry, typename Hits>
void walk_singly(Source& source, const FloatRayLanes<W>& r, const Entry& e, unsigned lanes,
                 Hits& hits, Floats<W>& closest, TraversalCounts* counts) {
    using Walker = SingleWalker<false, Count, HandOffSource<Source>>;
    for (; lanes; lanes &= lanes - 1) {
        const int l = __builtin_ctz(lanes);
        Walker w;
        if constexpr (kCopiedSource<Source>)
            w.source = source;
        else
            w.source = SharedSource<Source>{&source};
        w.start_at({e.along[l], e.disc[l], e.node, e.depth}, r.ray(l), hits.ignored(l),
                   hits.lane(l), closest[l]);
        while (!w.done()) w.step(counts);
        hits.set_lane(l, w.found);
        closest[l] = w.closest;
    }
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
