#pragma once
// One ray through the wide flake: a family's 9 spheres and 9 bounds in one pass of lanes
// (16 lanes: one register; 8: two; 4: three), hit children pushed nearest entry last so they
// pop first, entries popped beyond the current closest hit dropped. Per-ISA code.

#include <algorithm>
#include <cstdint>

#include "backends/common/family_visit.h"
#include "backends/common/interleave.h"
#include "backends/common/sphere_lanes.h"
#include "backends/flake-wide/wide_scene.h"
#include "backends/flake-wide/wide_source.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

using namespace sphereflake::SPHEREFLAKE_ISA_NS;

/// A walk's answer for one ray: the sphere, its float t, where its centre is stored.
struct Found {
    float t = 0;
    std::uint32_t id = kNoStoredSphere;
    std::uint32_t family = 0;
    int lane = -1;  ///< -1: the root
    int depth = 0;
};

/// A subtree still to visit: the family of a node, with the node's pre-order id and depth.
struct StackEntry {
    float along;  ///< b of the node's centre: the visiting order (siblings share a radius)
    float disc;   ///< bound_sq - miss_sq: with `along`, where the ray enters the bound
    std::uint32_t family;
    std::uint32_t id;
    std::int32_t depth;
};

/// Deep enough for 9 pending children at every depth of the deepest flake.
inline constexpr int kStackSize = 9 * kMaxFlakeLevel + 1;

/// The centre of the sphere a walk found.
inline glm::vec3 found_center(const WideScene& s, const Found& f) {
    if (f.lane < 0) return s.root_center;
    const Family& fam = s.families[f.family];
    return {fam.x[f.lane], fam.y[f.lane], fam.z[f.lane]};
}

/// One ray's walk, a family at a time, so that several rays can be kept in flight: a lone
/// ray's walk is one chain of dependent loads and tests, and the core overlaps the chains of
/// rays stepped in turn.
template <bool AnyHit, bool Count>
struct SingleWalker {
    static constexpr int W = kWidth;

    FloatRay r;
    float closest;
    Found found;
    int top = 0;
    StackEntry stack[kStackSize];

    bool done() const { return top == 0; }

    /// Carries on from where a group's shared start left ray `l` (wide_group_start.h):
    /// its closest hit so far and the root's children whose bounds it meets, pushed as
    /// step() pushes them.
    template <typename Start>
    void resume(const WideScene& s, const FloatRay& ray, const Start& g, int l) {
        r = ray;
        found = g.found[l];
        closest = g.closest[l];
        top = 0;
        const std::uint32_t id_step = s.depths[1].id_step;
        // The children ray l meets as bits, gathered without a branch per child.
        unsigned children = 0;
        for (int j = 0; j < 9; ++j) children |= (g.meets[j] >> l & 1u) << j;
        if (g.second[l] >= 0) children &= ~(1u << g.second[l]);  // popped by the group
        for (; children; children &= children - 1) {
            const auto j = static_cast<std::uint32_t>(__builtin_ctz(children));
            push_sorted(stack, 0, top,
                        StackEntry{g.along[j][l], g.disc[j][l], 1 + j, 1 + j * id_step, 1});
        }
        if (!(g.second_visited >> l & 1u)) return;
        // What the group's visit of root child j left: its family's children, above the
        // rest, as step() pushes them.
        const auto j = static_cast<std::uint32_t>(g.second[l]);
        const std::uint32_t family = 1 + j, node = 1 + j * id_step;
        const std::uint32_t child_step = s.depths[2].id_step;
        const int base = top;
        unsigned grandchildren = 0;
        for (int k = 0; k < 9; ++k) grandchildren |= (g.meets2[k] >> l & 1u) << k;
        for (; grandchildren; grandchildren &= grandchildren - 1) {
            const auto k = static_cast<std::uint32_t>(__builtin_ctz(grandchildren));
            __builtin_prefetch(&s.families[9 * family + 1 + k]);
            push_sorted(stack, base, top,
                        StackEntry{g.along2[k][l], g.disc2[k][l], 9 * family + 1 + k,
                                   node + 1 + k * child_step, 2});
        }
    }

    /// Pops pending families until one is not beyond the closest hit, and visits it.
    [[gnu::always_inline]] inline void step(const WideScene& s, TraversalCounts* counts) {
        // Entered beyond the closest hit: b - sqrt(disc) > closest, without the root. As near
        // as the hit is kept: a lower id may still tie. Dropped entries are skipped here, not
        // one per turn of the walkers: after a hit most pending entries are dropped.
        StackEntry e;
        for (;;) {
            e = stack[--top];
            const float to_far = e.along - closest;
            if (!(to_far > 0 && to_far * to_far > e.disc)) break;
            if (top == 0) return;
        }
        const Family& fam = s.families[e.family];
        const WideDepth& child = s.depths[static_cast<std::size_t>(e.depth) + 1];
        const bool inner = e.depth + 2 < s.level;
        if constexpr (Count) {
            ++counts->nodes;
            counts->sphere_tests += 9;
            if (inner) counts->bound_tests += 9;
        }
        const int base = top;
        const bool ended = visit_family<W>(
            r, child.radius_sq, child.bound_sq, inner, closest,
            [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                stored_centres<W>(fam, c, x, y, z);
            },
            [&](int j, float t) {
                const std::uint32_t id =
                    e.id + 1 + static_cast<std::uint32_t>(j) * child.id_step;
                if (id == r.ignore_sphere || !better(t, id, closest, found)) return false;
                closest = t;
                found = Found{t, id, e.family, j, e.depth + 1};
                return AnyHit;
            },
            [&](int j, float along, float disc) {
                const std::uint32_t family = 9 * e.family + 1 + static_cast<std::uint32_t>(j);
                __builtin_prefetch(&s.families[family]);
                push_sorted(stack, base, top,
                            StackEntry{along, disc, family,
                                       e.id + 1 + static_cast<std::uint32_t>(j) * child.id_step,
                                       e.depth + 1});
            });
        if (ended) top = 0;
    }
};

/// The rays of a group, kInFlight at a time stepped in turn, each carrying on from the
/// group's shared start `g`; calls done(l, found) as each one finishes.
template <bool AnyHit, bool Count, int kInFlight, typename Start, typename Done>
void walk_interleaved(const WideScene& s, const FloatRay* rays, int n, const Start& g,
                      TraversalCounts* counts, Done&& done) {
    using Walker = SingleWalker<AnyHit, Count>;
    Walker w[kInFlight];
    walk_in_turn<kInFlight>(
        w, n,
        [&](Walker& walker, int k) {
            if (g.finished >> k & 1u) {
                done(k, g.found[k]);
                return false;
            }
            walker.resume(s, rays[k], g, k);
            if (!walker.done()) return true;
            done(k, walker.found);  // the group's visits left it nothing
            return false;
        },
        [&](Walker& walker) { walker.step(s, counts); },
        [&](int k, const Walker& walker) { done(k, walker.found); });
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
