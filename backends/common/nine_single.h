#pragma once
// One ray through a 9-ary flake, written once for every family source (family_source.h):
// each visit opens a node's family, tests its 9 spheres and 9 child bounds in lanes
// (family_visit.h), and pushes the children met nearest entry last, so that they pop first
// (an any-hit walk in child order: push_pending()); entries that lie beyond the closest hit
// are dropped when popped. A walk is stepped a family at a time, so that several rays can be
// kept in flight (interleave.h). It starts from where the group's shared first visits left
// its ray (nine_group_start.h), or at the node where a packet handed it on
// (nine_hand_off.h). Per-ISA code.

#include <cstdint>
#include <cstring>

#include <glm/vec3.hpp>

#include "backends/common/family_visit.h"
#include "backends/common/found_lanes.h"
#include "backends/common/interleave.h"
#include "core/float_ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// A subtree still to visit: a node, its depth, and where the ray enters its bound.
template <typename Node>
struct WalkEntry {
    float along;  ///< b of the node's centre: the visiting order (siblings share a radius)
    float disc;   ///< bound_sq - miss_sq: with `along`, where the ray enters the bound
    Node node;
    std::int32_t depth;
};

template <bool AnyHit, bool Count, typename Source>
struct SingleWalker {
    static constexpr int W = kWidth;
    using Id = typename Source::Id;
    using Entry = WalkEntry<typename Source::Node>;
    using Found = WalkFound<Id>;
    /// Deep enough for 9 pending children at every depth of the deepest flake.
    static constexpr int kStackSize = 9 * Source::kMaxLevel + 1;

    Source source;
    SplatRay<W> r;
    Id ignore{};  ///< the ray's ignored sphere, all its bits
    float closest;
    Found found;
    int top = 0;
    Entry stack[kStackSize];

    bool done() const { return top == 0; }

    /// Carries on from where the group's first visits left ray `l` (nine_group_start.h).
    template <typename Start>
    void resume(const Start& g, int l, const FloatRay& ray, Id ignored) {
        source.adopt(g.source);
        take_ray(ray, ignored, g.found[l], g.closest[l]);
        top = g.top[l];
        // All of the group's slots, not `top` of them: a copy of fixed size is a few vector
        // moves, where a variable one is a call.
        static_assert(sizeof g.stack[l] <= sizeof stack);
        std::memcpy(stack, g.stack[l], sizeof g.stack[l]);
    }

    /// Carries on from the node of `e`, where a packet handed ray `ray` on (nine_hand_off.h).
    void start_at(const Entry& e, const FloatRay& ray, Id ignored, const Found& f, float c) {
        take_ray(ray, ignored, f, c);
        top = 1;
        stack[0] = e;
    }

    /// Pops pending entries until one is not beyond the closest hit, and visits it.
    [[gnu::always_inline]] inline void step(TraversalCounts* counts) {
        // Entered beyond the closest hit: b - sqrt(disc) > closest. As near as the hit is
        // kept: a lower id may still tie. Dropped entries are skipped here, not one per
        // turn of the walkers (docs/experiments.md: after a hit most pending entries drop).
        Entry e;
        for (;;) {
            e = stack[--top];
            const float to_far = e.along - closest;
            if (!(to_far > 0 && to_far * to_far > e.disc)) break;
            if (top == 0) return;
        }
        const int depth = e.depth + 1;  // the children's
        const auto& child = source.depth(depth);
        const bool inner = depth + 1 < source.level();
        if constexpr (Count) {
            ++counts->nodes;
            counts->sphere_tests += 9;
            if (inner) counts->bound_tests += 9;
        }
        const auto family = source.open(e.node, e.depth);
        const int base = top;
        const bool ended = visit_family<W>(
            r, child.radius_sq, child.bound_sq, inner, closest,
            [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                family.centres(c, x, y, z);
            },
            [&](int j, float t) {
                const Id id = family.first_id + Id(j) * child.id_step;
                if (id == ignore || !better(t, id, closest, found)) return false;
                closest = t;
                found = Found{t, id, family.centre(j), depth};
                return AnyHit;
            },
            [&](int j, float along, float disc) {
                const auto node = family.child(j);
                source.prefetch(node);
                push_pending<AnyHit>(stack, base, top, Entry{along, disc, node, depth},
                                     &Entry::along);
            });
        if (ended) top = 0;
    }

  private:
    /// The ray, its ignored sphere and its hit so far, as every start sets them.
    void take_ray(const FloatRay& ray, Id ignored, const Found& f, float c) {
        r = SplatRay<W>(ray);
        ignore = ignored;
        found = f;
        closest = c;
    }
};

/// The rays of a group, kInFlight at a time stepped in turn, each carrying on from the
/// group's start `g`; calls done(l, found) as each one finishes. ignore[l]: ray l's ignored
/// sphere.
template <bool AnyHit, bool Count, int kInFlight, typename Source, typename Start,
          typename Done>
void walk_interleaved(const FloatRay* rays, const typename Source::Id* ignore, int n,
                      const Start& g, TraversalCounts* counts, Done&& done) {
    using Walker = SingleWalker<AnyHit, Count, Source>;
    Walker w[kInFlight];
    walk_in_turn<kInFlight>(
        w, n,
        [&](Walker& walker, int k) {
            if (g.finished >> k & 1u) {
                done(k, g.found[k]);
                return false;
            }
            walker.resume(g, k, rays[k], ignore[k]);
            return true;
        },
        [&](Walker& walker) { walker.step(counts); },
        [&](int k, const Walker& walker) { done(k, walker.found); });
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
