#pragma once
// The first visits of every single-ray walk, done for a whole group at once: each ray of a
// group tests the root, then (when it meets the root's bound) the root's family, opened once
// for the group, so those tests run with one ray per lane and every lane shares the
// family's centres. Each lane does exactly SingleWalker's tests in its order (spheres
// j = 0..8 against the running closest hit, then the child bounds against the final one,
// pushed as step() pushes them), and hands the walk the stack it would have had. (A second
// visit in lanes, each ray's nearest root child with its family gathered, was dropped:
// measured slower, docs/experiments.md, 2026-12-16.) Per-ISA code.

#include <cstdint>

#include "backends/common/nine_single.h"
#include "backends/common/packet_sinks.h"
#include "backends/common/ray_lanes.h"
#include "backends/common/sphere_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Where each ray of a group stands after the group's visits: its closest hit so far and
/// its pending entries, as its walk's stack holds them.
template <int W, typename Source>
struct GroupStart {
    using Id = typename Source::Id;
    using Entry = WalkEntry<typename Source::Node>;
    /// The root's 9 children.
    static constexpr int kPending = 9;

    Source source;  ///< what the group opened (a placed source keeps the root's family)
    WalkFound<Id> found[W];
    float closest[W];
    int top[W] = {};
    Entry stack[W][kPending];
    unsigned finished = 0;  ///< bit l: ray l has nothing left to visit
};

/// The group's visits of the rays of `r` (ray l ignores ignore[l]).
template <bool AnyHit, bool Count, int W, typename Source>
void start_group(GroupStart<W, Source>& g, const FloatRayLanes<W>& r,
                 const typename Source::Id* ignore, TraversalCounts* counts) {
    using Id = typename Source::Id;
    using Entry = typename GroupStart<W, Source>::Entry;
    Source& source = g.source;
    const UInts<W> zero_u{};
    const unsigned traced_bits = r.traceable;  // lanes from n on are never traceable
    const Ints<W> traced = (lane_bits<W>() & traced_bits) != zero_u;
    const Floats<W> tnear = traced ? r.tnear : splat<W>(INFINITY);
    Floats<W> closest = traced ? r.tfar : splat<W>(-INFINITY);
    unsigned finished = 0, visiting = 0;

    // SingleWalker's sphere accept, for lane l: sphere `id` (centre c, at depth d) met at t.
    const auto offer = [&](int l, float t, Id id, const glm::vec3& c, int d) {
        if (id == ignore[l] || !better(t, id, closest[l], g.found[l])) return;
        closest[l] = t;
        g.found[l] = WalkFound<Id>{t, id, c, d};
        if constexpr (AnyHit) visiting &= ~(1u << l), finished |= 1u << l;
    };
    // The candidates of sphere `id` (centre c, at depth d) among `lanes`, in lane order.
    const auto offer_sphere = [&](const LaneProjection<W>& p, Floats<W> radius_sq,
                                  unsigned lanes, Id id, const glm::vec3& c, int d) {
        unsigned candidates =
            cmp_bits<Cmp::kGe, W>(radius_sq - p.miss_sq, splat<W>(0.0f)) & lanes;
        if (!candidates) return;
        const Floats<W> f_sq =
            offset_sq_lanes<W>(r.ox, r.oy, r.oz, splat<W>(c.x), splat<W>(c.y), splat<W>(c.z));
        const Floats<W> t = sphere_t_lanes<W>(p, f_sq, radius_sq, tnear);
        candidates &= cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLe, W>(t, closest);
        for (; candidates; candidates &= candidates - 1) {
            const int l = __builtin_ctz(candidates);
            offer(l, t[l], id, c, d);
        }
    };

    // The root sphere (id 0), then the root's bound.
    const glm::vec3 root_centre = source.root_center();
    const LaneProjection<W> root =
        project_lanes<W>(r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, splat<W>(root_centre.x),
                         splat<W>(root_centre.y), splat<W>(root_centre.z));
    offer_sphere(root, splat<W>(source.depth(0).radius_sq), traced_bits, Id(0), root_centre, 0);
    if (source.level() > 1) {
        const LaneSpan<W> span = ball_span_lanes<W>(root, splat<W>(source.depth(0).bound_sq));
        visiting = mask_bits<W>(traced & (span.entry < closest) & (span.exit > tnear)) &
                   traced_bits & ~finished;
    }

    if (visiting) {
        // step() on the root's family (depth 1), a ray per lane.
        const auto family = source.open(source.root(), 0);
        const auto& child = source.depth(1);
        const bool inner = 2 < source.level();
        if constexpr (Count) {  // a family visit per ray, as SingleWalker::step() counts one
            const auto rays = static_cast<std::uint64_t>(__builtin_popcount(visiting));
            counts->nodes += rays;
            counts->sphere_tests += 9 * rays;
            if (inner) counts->bound_tests += 9 * rays;
        }
        const Floats<W> radius_sq = splat<W>(child.radius_sq);
        LaneProjection<W> proj[9];
        for (int j = 0; j < 9; ++j) {
            const glm::vec3 c = family.centre(j);
            proj[j] = project_lanes<W>(r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, splat<W>(c.x),
                                       splat<W>(c.y), splat<W>(c.z));
            const Id id = family.first_id + Id(j) * child.id_step;
            offer_sphere(proj[j], radius_sq, visiting, id, c, 1);
        }
        // The child bounds each ray meets (against its closest hit after the family's
        // spheres), pushed as step() pushes them, in child order.
        const Floats<W> bound_sq = splat<W>(inner ? child.bound_sq : 0.0f);
        for (int j = 0; inner && j < 9; ++j) {
            const Floats<W> disc = bound_sq - proj[j].miss_sq;
            unsigned meets =
                segment_meets_ball_bits<W>(proj[j], disc, tnear, closest) & visiting;
            for (; meets; meets &= meets - 1) {
                const int l = __builtin_ctz(meets);
                const auto node = family.child(j);
                source.prefetch(node);
                push_pending<AnyHit>(g.stack[l], 0, g.top[l],
                                     Entry{proj[j].along[l], disc[l], node, 1}, &Entry::along);
            }
        }
    }

    for (int l = 0; l < W; ++l) {
        g.closest[l] = closest[l];
        if (g.top[l] == 0) finished |= 1u << l;
    }
    g.finished = finished | ~visiting;  // an any-hit walk's hit took its lane from visiting
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
