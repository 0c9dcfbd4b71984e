#pragma once
// One ray against the 9 children of a family, a register of lanes at a time (16 lanes: one
// register; 8: two; 4: three): what a single-ray visit of flake-wide (stored centres) and of
// flake-procedural (centres placed on the spot) does, written once. The 9 spheres first, in
// lane order, each candidate offered against the closest hit as it is then; then, for inner
// families, each child bound the ray's segment meets, in lane order, against the closest hit
// after the spheres. Per-ISA code.

#include <algorithm>
#include <limits>

#include "backends/common/sphere_lanes.h"
#include "core/float_ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Pushes `e` into the pending part [base, top) of a walk's stack, kept sorted farthest
/// first by `e.*key` (a single walk's `along`, a packet's `key`), so that the nearest pops
/// first (close to entry order, since siblings share a radius; the entry order itself
/// measured no fewer visits).
template <typename Entry, typename Key>
inline void push_sorted(Entry* stack, int base, int& top, const Entry& e, Key Entry::*key) {
    int i = top++;
    while (i > base && stack[i - 1].*key < e.*key) {
        stack[i] = stack[i - 1];
        --i;
    }
    stack[i] = e;
}

/// Pushes a pending entry of a walk: an any-hit walk in child order, since any blocker
/// ends it and a ray that reaches its light visits every bound it meets whatever the order
/// (unsorted, shadow rays visited no more families and took fewer instructions and
/// branch misses: docs/experiments.md, 2026-12-21); a closest-hit walk sorted (push_sorted).
template <bool AnyHit, typename Entry, typename Key>
inline void push_pending(Entry* stack, int base, int& top, const Entry& e, Key Entry::*key) {
    if constexpr (AnyHit)
        stack[top++] = e;
    else
        push_sorted(stack, base, top, e, key);
}

/// Accepts a hit when it is nearer, or as near with a lower id (the order backends promise);
/// t == tfar before any hit is outside the segment. `found.id` is the largest Id for none.
template <typename Id, typename Found>
inline bool better(float t, Id id, float closest, const Found& found) {
    return t < closest ||
           (t == closest && found.id != std::numeric_limits<Id>::max() && id < found.id);
}

/// One ray's fields in every lane, splatted once per walk rather than on every visit: the
/// visit then reads them as memory operands.
template <int W>
struct SplatRay {
    Floats<W> ox, oy, oz, dx, dy, dz, tnear;

    SplatRay() = default;
    explicit SplatRay(const FloatRay& r)
        : ox(splat<W>(r.origin.x)),
          oy(splat<W>(r.origin.y)),
          oz(splat<W>(r.origin.z)),
          dx(splat<W>(r.direction.x)),
          dy(splat<W>(r.direction.y)),
          dz(splat<W>(r.direction.z)),
          tnear(splat<W>(r.tnear)) {}
};

/// Registers of lanes that hold a family's 9 children.
template <int W>
inline constexpr int kFamilyChunks = (9 + W - 1) / W;

/// `centres(c, x, y, z)` fills register c of the 9 centres (lanes past 8 are ignored).
/// on_sphere(j, t): child j's sphere is met at t, past tnear and not beyond `closest`; it
/// returns true to end the visit (an any-hit walk's first hit), and may lower `closest`.
/// on_bound(j, along, disc): the segment meets child j's bound (the squared entry test's b
/// and bound_sq - miss_sq). Returns true when on_sphere ended the visit.
template <int W, typename Centres, typename OnSphere, typename OnBound>
[[gnu::always_inline]] inline bool visit_family(const SplatRay<W>& r, float radius_sq,
                                                float bound_sq, bool inner,
                                                const float& closest, Centres&& centres,
                                                OnSphere&& on_sphere, OnBound&& on_bound) {
    constexpr int kChunks = kFamilyChunks<W>;
    const auto& [ox, oy, oz, dx, dy, dz, tnear] = r;
    const Floats<W> radius = splat<W>(radius_sq);
    LaneProjection<W> proj[kChunks];
    for (int c = 0; c < kChunks; ++c) {
        const int lanes = std::min(W, 9 - c * W);
        Floats<W> x, y, z;
        centres(c, x, y, z);
        proj[c] = project_lanes<W>(ox, oy, oz, dx, dy, dz, x, y, z);
        const unsigned valid = (1u << lanes) - 1;
        unsigned candidates =
            cmp_bits<Cmp::kGe, W>(radius - proj[c].miss_sq, splat<W>(0.0f)) & valid;
        if (!candidates) continue;
        const Floats<W> t =
            sphere_t_lanes<W>(proj[c], offset_sq_lanes<W>(ox, oy, oz, x, y, z), radius, tnear);
        candidates &=
            cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLe, W>(t, splat<W>(closest));
        for (; candidates; candidates &= candidates - 1) {
            const int l = __builtin_ctz(candidates);
            if (on_sphere(c * W + l, t[l])) return true;
        }
    }
    if (!inner) return false;
    const Floats<W> bound = splat<W>(bound_sq);
    for (int c = 0; c < kChunks; ++c) {
        const int lanes = std::min(W, 9 - c * W);
        const unsigned valid = (1u << lanes) - 1;
        const Floats<W> disc = bound - proj[c].miss_sq;
        unsigned meets =
            segment_meets_ball_bits<W>(proj[c], disc, tnear, splat<W>(closest)) & valid;
        for (; meets; meets &= meets - 1) {
            const int l = __builtin_ctz(meets);
            on_bound(c * W + l, proj[c].along[l], disc[l]);
        }
    }
    return false;
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
