#pragma once
// One ray through the wide flake: a family's 9 spheres and 9 bounds in one pass of lanes
// (16 lanes: one register; 8: two; 4: three), hit children pushed nearest entry last so they
// pop first, entries popped beyond the current closest hit dropped. Per-ISA code.

#include <algorithm>
#include <cstdint>

#include "backends/common/sphere_lanes.h"
#include "backends/flake-wide/wide_scene.h"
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

/// Pushes `e` into the pending part [base, top) kept sorted farthest first.
inline void push_sorted(StackEntry* stack, int base, int& top, const StackEntry& e) {
    int i = top++;
    while (i > base && stack[i - 1].along < e.along) {
        stack[i] = stack[i - 1];
        --i;
    }
    stack[i] = e;
}

/// Accepts a hit when it is nearer, or as near with a lower id (the order backends promise);
/// t == tfar before any hit is outside the segment.
inline bool better(float t, std::uint32_t id, float closest, const Found& found) {
    return t < closest || (t == closest && found.id != kNoStoredSphere && id < found.id);
}

/// One ray's walk, a family at a time, so that several rays can be kept in flight: a lone
/// ray's walk is one chain of dependent loads and tests, and the core overlaps the chains of
/// rays stepped in turn.
template <bool AnyHit, bool Count>
struct SingleWalker {
    static constexpr int W = kWidth;
    static constexpr int kChunks = (9 + W - 1) / W;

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
        const Floats<W> ox = splat<W>(r.origin.x), oy = splat<W>(r.origin.y),
                        oz = splat<W>(r.origin.z), dx = splat<W>(r.direction.x),
                        dy = splat<W>(r.direction.y), dz = splat<W>(r.direction.z),
                        tnear = splat<W>(r.tnear);
        const Family& fam = s.families[e.family];
        const WideDepth& child = s.depths[static_cast<std::size_t>(e.depth) + 1];
        const bool inner = e.depth + 2 < s.level;
        if constexpr (Count) {
            ++counts->nodes;
            counts->sphere_tests += 9;
            if (inner) counts->bound_tests += 9;
        }
        const Floats<W> radius_sq = splat<W>(child.radius_sq);
        LaneProjection<W> proj[kChunks];
        for (int c = 0; c < kChunks; ++c) {
            const int lanes = std::min(W, 9 - c * W);
            proj[c] = project_lanes<W>(
                ox, oy, oz, dx, dy, dz, load_first<W>(fam.x + c * W, lanes),
                load_first<W>(fam.y + c * W, lanes), load_first<W>(fam.z + c * W, lanes));
            const unsigned valid = (1u << lanes) - 1;
            unsigned candidates =
                cmp_bits<Cmp::kGe, W>(radius_sq - proj[c].miss_sq, splat<W>(0.0f)) & valid;
            if (!candidates) continue;
            const Floats<W> t = sphere_t_lanes<W>(proj[c], radius_sq, tnear);
            candidates &=
                cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLe, W>(t, splat<W>(closest));
            while (candidates) {
                const int l = __builtin_ctz(candidates);
                candidates &= candidates - 1;
                const int j = c * W + l;
                const std::uint32_t id =
                    e.id + 1 + static_cast<std::uint32_t>(j) * child.id_step;
                if (id == r.ignore_sphere || !better(t[l], id, closest, found)) continue;
                closest = t[l];
                found = Found{t[l], id, e.family, j, e.depth + 1};
                if constexpr (AnyHit) {
                    top = 0;
                    return;
                }
            }
        }
        if (!inner) return;
        const Floats<W> bound_sq = splat<W>(child.bound_sq);
        const int base = top;
        for (int c = 0; c < kChunks; ++c) {
            const int lanes = std::min(W, 9 - c * W);
            const unsigned valid = (1u << lanes) - 1;
            const Floats<W> disc = bound_sq - proj[c].miss_sq;
            unsigned meets =
                (segment_meets_ball_bits<W>(proj[c], disc, tnear, splat<W>(closest))) & valid;
            while (meets) {
                const int l = __builtin_ctz(meets);
                meets &= meets - 1;
                const auto j = static_cast<std::uint32_t>(c * W + l);
                const std::uint32_t family = 9 * e.family + 1 + j;
                __builtin_prefetch(&s.families[family]);
                push_sorted(stack, base, top,
                            StackEntry{proj[c].along[l], disc[l], family,
                                       e.id + 1 + j * child.id_step, e.depth + 1});
            }
        }
    }
};

/// The rays of a group, kInFlight at a time stepped in turn, each carrying on from the
/// group's shared start `g`; calls done(l, found) as each one finishes.
template <bool AnyHit, bool Count, int kInFlight, typename Start, typename Done>
void walk_interleaved(const WideScene& s, const FloatRay* rays, int n, const Start& g,
                      TraversalCounts* counts, Done&& done) {
    SingleWalker<AnyHit, Count> w[kInFlight];
    int ray_of[kInFlight];
    int next = 0, running = 0;
    // Gives walker i the next ray with families left; rays without finish at once.
    const auto refill = [&](int i) {
        ray_of[i] = -1;
        for (; next < n; ++next) {
            if (g.finished >> next & 1u) {
                done(next, g.found[next]);
                continue;
            }
            w[i].resume(s, rays[next], g, next);
            if (w[i].done()) {  // the group's visits left it nothing
                done(next, w[i].found);
                continue;
            }
            ray_of[i] = next++;
            ++running;
            return;
        }
    };
    for (int i = 0; i < kInFlight; ++i) refill(i);
    while (running > 0) {
        for (int i = 0; i < kInFlight; ++i) {
            if (ray_of[i] < 0) continue;
            w[i].step(s, counts);
            if (!w[i].done()) continue;
            done(ray_of[i], w[i].found);
            --running;
            refill(i);
        }
    }
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
