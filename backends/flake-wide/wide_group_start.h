#pragma once
// The first two visits of every single-ray walk, done for a whole group at once: each ray of
// a group tests the root, then (when it meets the root's bound) the root's family, so those
// tests run with one ray per lane and every lane shares the family's loads. Each lane does
// exactly SingleWalker's tests in its order (spheres j = 0..8 against the running closest
// hit, then the child bounds against the final one), so the walkers that carry on from here
// find what they would have found from the root. Measured in docs/layouts.md: on random rays
// these two visits were a third of a level-6 walk, each a chain of dependent tests and
// branches per ray. Per-ISA code.

#include <cstdint>

#include "backends/common/ray_lanes.h"
#include "backends/flake-wide/wide_single.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

/// Where each ray of a group stands after the root and the root's family.
template <int W>
struct GroupStart {
    Found found[W];
    float closest[W];
    unsigned finished = 0;  ///< bit l: ray l has nothing left to visit
    /// Child j of the root: bit l where ray l meets its bound (and is not finished).
    unsigned meets[9] = {};
    float along[9][W], disc[9][W];  ///< the pending entry's key and bound test, per child

    /// The second visit: the root's child each ray popped next (-1: none), whether it was
    /// visited (not dropped as beyond the closest hit), and what its family left pending.
    int second[W];
    unsigned second_visited = 0;
    unsigned meets2[9] = {};
    float along2[9][W], disc2[9][W];
};

/// SingleWalker's next step for every ray with a pending child of the root: it pops the
/// nearest (the stack's top: least b, the later push on a tie), drops it when the closest
/// hit lies before its bound, else visits its family, a ray per lane, the 9 centres of each
/// lane's own family gathered.
template <bool AnyHit, bool Count, int W>
void visit_second(const WideScene& s, const FloatRayLanes<W>& r, Floats<W> tnear,
                  const UInts<W>& ignore, const LaneProjection<W>* proj, Floats<W>& closest,
                  unsigned& finished, GroupStart<W>& g, TraversalCounts* counts) {
    UInts<W> lane_bit;
    for (int l = 0; l < W; ++l) lane_bit[l] = 1u << l;
    const UInts<W> zero_u{};
    Floats<W> key = splat<W>(INFINITY), key_disc{};
    Ints<W> child = Ints<W>{} - 1;
    for (int j = 0; j < 9; ++j) {
        const Ints<W> nearer = ((lane_bit & g.meets[j]) != zero_u) & (proj[j].along <= key);
        key = nearer ? proj[j].along : key;
        key_disc = nearer ? load<W>(g.disc[j]) : key_disc;
        child = nearer ? Ints<W>{} + j : child;
    }
    for (int l = 0; l < W; ++l) g.second[l] = child[l];
    const unsigned popped = mask_bits<W>(child >= 0) & ~finished;
    const Floats<W> to_far = key - closest;
    const unsigned beyond = cmp_bits<Cmp::kGt, W>(to_far, splat<W>(0.0f)) &
                            cmp_bits<Cmp::kGt, W>(to_far * to_far, key_disc);
    unsigned visiting = popped & ~beyond;
    g.second_visited = visiting;
    if (!visiting) return;

    const WideDepth& parent = s.depths[1];
    const WideDepth& depth = s.depths[2];
    const bool inner = 3 < s.level;
    if constexpr (Count) {
        const auto rays = static_cast<std::uint64_t>(__builtin_popcount(visiting));
        counts->nodes += rays;
        counts->sphere_tests += 9 * rays;
        if (inner) counts->bound_tests += 9 * rays;
    }
    // Lane l visits the family of root child j: families[1 + j], its node id 1 + j * step.
    const Ints<W> family = child + 1;
    const UInts<W> node = UInts<W>{} + 1 + reinterpret_cast<UInts<W>>(child) * parent.id_step;
    const float* base = s.families[0].x;
    constexpr int kFamilyFloats = sizeof(Family) / sizeof(float);
    const Ints<W> at = (child >= 0 ? family : Ints<W>{}) * kFamilyFloats;
    const Floats<W> radius_sq = splat<W>(depth.radius_sq);
    LaneProjection<W> proj2[9];
    for (int k = 0; k < 9; ++k) {
        proj2[k] = project_lanes<W>(r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, gather<W>(base, at + k),
                                    gather<W>(base, at + 9 + k), gather<W>(base, at + 18 + k));
        unsigned candidates =
            cmp_bits<Cmp::kGe, W>(radius_sq - proj2[k].miss_sq, splat<W>(0.0f)) & visiting;
        if (!candidates) continue;
        const Floats<W> t = sphere_t_lanes<W>(proj2[k], radius_sq, tnear);
        candidates &= cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLe, W>(t, closest);
        for (; candidates; candidates &= candidates - 1) {
            const int l = __builtin_ctz(candidates);
            const std::uint32_t id =
                node[l] + 1 + static_cast<std::uint32_t>(k) * depth.id_step;
            if (id == ignore[l] || !better(t[l], id, closest[l], g.found[l])) continue;
            closest[l] = t[l];
            g.found[l] = Found{t[l], id, static_cast<std::uint32_t>(family[l]), k, 2};
            if constexpr (AnyHit) visiting &= ~(1u << l), finished |= 1u << l;
        }
    }
    if (!inner) return;
    const Floats<W> bound_sq = splat<W>(depth.bound_sq);
    for (int k = 0; k < 9; ++k) {
        const Floats<W> disc = bound_sq - proj2[k].miss_sq;
        g.meets2[k] = segment_meets_ball_bits<W>(proj2[k], disc, tnear, closest) & visiting;
        store<W>(g.along2[k], proj2[k].along);
        store<W>(g.disc2[k], disc);
    }
}

template <bool AnyHit, bool Count, int W = kWidth>
GroupStart<W> start_group(const WideScene& s, const FloatRayLanes<W>& r,
                          TraversalCounts* counts) {
    GroupStart<W> g;
    for (int& c : g.second) c = -1;
    UInts<W> lane_bit;
    for (int l = 0; l < W; ++l) lane_bit[l] = 1u << l;
    const UInts<W> zero_u{};
    const Ints<W> traced = (lane_bit & r.traceable) != zero_u;
    const Floats<W> tnear = traced ? r.tnear : splat<W>(INFINITY);
    Floats<W> closest = traced ? r.tfar : splat<W>(-INFINITY);
    const UInts<W> ignore = r.ignore;

    // The root sphere (id 0, unless ignored), then the root's bound.
    const LaneProjection<W> root =
        project_lanes<W>(r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, splat<W>(s.root_center.x),
                         splat<W>(s.root_center.y), splat<W>(s.root_center.z));
    const Floats<W> root_r_sq = splat<W>(s.depths[0].radius_sq);
    const Ints<W> root_within =
        traced & (root_r_sq - root.miss_sq >= splat<W>(0.0f)) & (ignore != zero_u);
    unsigned finished = 0;
    if (mask_bits<W>(root_within)) {
        const Floats<W> t = sphere_t_lanes<W>(root, root_r_sq, tnear);
        const Ints<W> accept = root_within & (t > tnear) & (t < closest);
        for (unsigned bits = mask_bits<W>(accept); bits; bits &= bits - 1) {
            const int l = __builtin_ctz(bits);
            g.found[l] = Found{t[l], 0, 0, -1, 0};
        }
        closest = accept ? t : closest;
        if constexpr (AnyHit) finished |= mask_bits<W>(accept);
    }
    unsigned visiting = 0;
    if (s.level > 1) {
        const LaneSpan<W> span = ball_span_lanes<W>(root, splat<W>(s.depths[0].bound_sq));
        visiting =
            mask_bits<W>(traced & (span.entry < closest) & (span.exit > tnear)) & ~finished;
    }
    finished |= ~visiting;

    if (visiting) {
        // SingleWalker::step() on the root's family (depth 1), a ray per lane.
        const Family& fam = s.families[0];
        const WideDepth& child = s.depths[1];
        const bool inner = 2 < s.level;
        if constexpr (Count) {
            const auto rays = static_cast<std::uint64_t>(__builtin_popcount(visiting));
            counts->nodes += rays;
            counts->sphere_tests += 9 * rays;
            if (inner) counts->bound_tests += 9 * rays;
        }
        const Floats<W> radius_sq = splat<W>(child.radius_sq);
        LaneProjection<W> proj[9];
        for (int j = 0; j < 9; ++j) {
            proj[j] = project_lanes<W>(r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, splat<W>(fam.x[j]),
                                       splat<W>(fam.y[j]), splat<W>(fam.z[j]));
            unsigned candidates =
                cmp_bits<Cmp::kGe, W>(radius_sq - proj[j].miss_sq, splat<W>(0.0f)) & visiting;
            if (!candidates) continue;
            const Floats<W> t = sphere_t_lanes<W>(proj[j], radius_sq, tnear);
            candidates &= cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLe, W>(t, closest);
            const std::uint32_t id = 1 + static_cast<std::uint32_t>(j) * child.id_step;
            for (; candidates; candidates &= candidates - 1) {
                const int l = __builtin_ctz(candidates);
                if (id == ignore[l] || !better(t[l], id, closest[l], g.found[l])) continue;
                closest[l] = t[l];
                g.found[l] = Found{t[l], id, 0, j, 1};
                if constexpr (AnyHit) visiting &= ~(1u << l), finished |= 1u << l;
            }
        }
        if (inner) {
            const Floats<W> bound_sq = splat<W>(child.bound_sq);
            unsigned any = 0;
            for (int j = 0; j < 9; ++j) {
                const Floats<W> disc = bound_sq - proj[j].miss_sq;
                g.meets[j] =
                    segment_meets_ball_bits<W>(proj[j], disc, tnear, closest) & visiting;
                any |= g.meets[j];
                store<W>(g.along[j], proj[j].along);
                store<W>(g.disc[j], disc);
            }
            finished |= visiting & ~any;
            visit_second<AnyHit, Count>(s, r, tnear, ignore, proj, closest, finished, g,
                                        counts);
        } else {
            finished |= visiting;
        }
    }
    store<W>(g.closest, closest);
    g.finished = finished;
    return g;
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
