#pragma once
// A packet of kWidth rays (16 with AVX-512, 8 with AVX2, 4 with SSE2) through the wide flake:
// one ray per lane, the 9 children of a family taken one after the other, so coherent rays
// share every family load and each lane does exactly the single walk's tests. A pushed child
// keeps the entry distance of every ray that met its bound; when it is popped, rays whose
// closest hit is already nearer drop out. Per-ISA code.

#include <cstdint>

#include "backends/common/packet_beam.h"
#include "backends/common/ray_lanes.h"
#include "backends/flake-wide/wide_single.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

/// A subtree still to visit by some rays of the packet.
template <int W>
struct PacketEntry {
    // Each ray's b and bound_sq - miss_sq for the node's bound (meaningful where in `rays`):
    // the single walk's entry test, squared, so that no lane takes a square root for it.
    Floats<W> along, disc;
    unsigned rays;  ///< the rays that met the bound
    float key;      ///< the first such ray's b: the packet's visiting order
    std::uint32_t family, id;
    std::int32_t depth;
};

/// The answers of one packet, lane by lane.
template <int W>
struct PacketFound {
    Floats<W> t;
    UInts<W> id;  ///< kNoStoredSphere: miss
    // The sphere's centre, kept with each accepted hit (three blends) rather than found
    // again from its family slot per lane afterwards: that took 20-odd scalar instructions
    // per hit ray, next to some 50 for the whole packet walk per ray at level 6.
    Floats<W> cx, cy, cz;
    UInts<W> depth;  ///< the sphere's depth
};

template <bool AnyHit, bool Count, int W = kWidth>
PacketFound<W> walk_packet(const WideScene& s, const FloatRayLanes<W>& r,
                           TraversalCounts* counts) {
    PacketFound<W> found{splat<W>(0.0f), UInts<W>{} + kNoStoredSphere,
                         splat<W>(0.0f), splat<W>(0.0f),
                         splat<W>(0.0f), UInts<W>{}};
    if constexpr (Count) ++counts->packets;
    UInts<W> lane_bit;
    for (int l = 0; l < W; ++l) lane_bit[l] = 1u << l;
    const UInts<W> zero_u{};
    // Lanes without a ray to trace get an empty segment, so they meet nothing (their
    // coordinates are zeros: to_float_rays() leaves them so).
    const Ints<W> traced = (lane_bit & r.traceable) != zero_u;
    const Floats<W> ox = r.ox, oy = r.oy, oz = r.oz, dx = r.dx, dy = r.dy, dz = r.dz;
    const Floats<W> tnear = traced ? r.tnear : splat<W>(INFINITY);
    Floats<W> closest = traced ? r.tfar : splat<W>(-INFINITY);
    const UInts<W> ignore = traced ? r.ignore : UInts<W>{} + kNoStoredSphere;
    // The root sphere (id 0, unless ignored), then the root's bound, for every lane.
    const LaneProjection<W> root =
        project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(s.root_center.x),
                         splat<W>(s.root_center.y), splat<W>(s.root_center.z));
    const Floats<W> root_r_sq = splat<W>(s.depths[0].radius_sq);
    const Ints<W> root_within =
        (root_r_sq - root.miss_sq >= splat<W>(0.0f)) & (ignore != zero_u);
    unsigned live = (r.n >= 32 ? 0u : 1u << r.n) - 1;  // untraceable ones fail the bound test
    if (mask_bits<W>(root_within)) {
        const Floats<W> t = sphere_t_lanes<W>(root, root_r_sq, tnear);
        const Ints<W> accept = root_within & (t > tnear) & (t < closest);
        found.t = accept ? t : found.t;
        found.id = accept ? zero_u : found.id;
        found.cx = accept ? splat<W>(s.root_center.x) : found.cx;
        found.cy = accept ? splat<W>(s.root_center.y) : found.cy;
        found.cz = accept ? splat<W>(s.root_center.z) : found.cz;
        if constexpr (AnyHit) {
            live &= ~mask_bits<W>(accept);
            closest = accept ? splat<W>(-INFINITY) : closest;
        } else {
            closest = accept ? t : closest;
        }
    }
    if (s.level == 1) return found;
    {
        const LaneSpan<W> span = ball_span_lanes<W>(root, splat<W>(s.depths[0].bound_sq));
        live &= mask_bits<W>((span.entry < closest) & (span.exit > tnear));
    }
    if (!live) return found;

    const PacketBeam beam = packet_beam<W>(r, traced);
    PacketEntry<W> stack[kStackSize];
    int top = 0;
    stack[top++] = PacketEntry<W>{tnear, splat<W>(INFINITY), live, 0.0f, 0, 0, 0};
    while (top > 0) {
        const PacketEntry<W>& e = stack[--top];
        // Rays whose closest hit lies before the bound's entry drop out: b - sqrt(disc) >
        // closest, squared as in the single walk (a tie is kept: a lower id may lie there).
        const Floats<W> to_far = e.along - closest;
        const unsigned beyond = cmp_bits<Cmp::kGt, W>(to_far, splat<W>(0.0f)) &
                                cmp_bits<Cmp::kGt, W>(to_far * to_far, e.disc);
        const unsigned active = e.rays & live & ~beyond;
        if (!active) continue;
        const std::uint32_t family = e.family, owner = e.id;
        const int depth = e.depth + 1;  // the children's depth
        const Family& fam = s.families[family];
        const WideDepth& child = s.depths[static_cast<std::size_t>(depth)];
        const bool inner = depth + 1 < s.level;
        const unsigned near_children = beam_meets_family<W>(
            beam,
            [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                stored_centres<W>(fam, c, x, y, z);
            },
            child.reach);
        if constexpr (Count) {
            // Each ray tests the children the beam comes near (once for the whole packet,
            // counted as one bound test per child and packet), not all nine.
            const auto rays_here = static_cast<unsigned>(__builtin_popcount(active));
            const auto tested = static_cast<unsigned>(__builtin_popcount(near_children));
            ++counts->packet_nodes;
            counts->nodes += rays_here;
            counts->sphere_tests += tested * rays_here;
            counts->bound_tests += 9 + (inner ? tested * rays_here : 0);
        }
        const Floats<W> radius_sq = splat<W>(child.radius_sq),
                        bound_sq = splat<W>(child.bound_sq);
        const int base = top;
        for (unsigned near = near_children; near; near &= near - 1) {
            const auto j = static_cast<std::uint32_t>(__builtin_ctz(near));
            const LaneProjection<W> p =
                project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(fam.x[j]), splat<W>(fam.y[j]),
                                 splat<W>(fam.z[j]));
            const std::uint32_t id = owner + 1 + j * child.id_step;
            // As bits first (a compare straight into a mask register): most children are
            // missed by the whole packet, and only then is the vector mask built.
            const unsigned within_bits =
                cmp_bits<Cmp::kGe, W>(radius_sq - p.miss_sq, splat<W>(0.0f)) & active;
            if (within_bits) {
                const Ints<W> within = (lane_bit & within_bits) != zero_u;
                const Floats<W> t = sphere_t_lanes<W>(p, radius_sq, tnear);
                const UInts<W> ids = UInts<W>{} + id;
                // better(): nearer, or as near with a lower id; never the ignored sphere.
                const Ints<W> accept =
                    within & (t > tnear) & (ids != ignore) &
                    ((t < closest) |
                     ((t == closest) & (found.id != kNoStoredSphere) & (ids < found.id)));
                if (const unsigned bits = mask_bits<W>(accept)) {
                    found.t = accept ? t : found.t;
                    found.id = accept ? ids : found.id;
                    found.cx = accept ? splat<W>(fam.x[j]) : found.cx;
                    found.cy = accept ? splat<W>(fam.y[j]) : found.cy;
                    found.cz = accept ? splat<W>(fam.z[j]) : found.cz;
                    found.depth = accept ? UInts<W>{} + std::uint32_t(depth) : found.depth;
                    if constexpr (AnyHit) {
                        live &= ~bits;
                        if (!live) return found;
                        closest = accept ? splat<W>(-INFINITY) : closest;
                    } else {
                        closest = accept ? t : closest;
                    }
                }
            }
            if (!inner) continue;
            const Floats<W> disc = bound_sq - p.miss_sq;
            const unsigned meets =
                segment_meets_ball_bits<W>(p, disc, tnear, closest) & active & live;
            if (!meets) continue;
            PacketEntry<W> child_entry{
                p.along, disc, meets, p.along[__builtin_ctz(meets)], 9 * family + 1 + j,
                id,      depth};
            // Farthest first below, nearest on top.
            int i = top++;
            while (i > base && stack[i - 1].key < child_entry.key) {
                stack[i] = stack[i - 1];
                --i;
            }
            stack[i] = child_entry;
        }
    }
    return found;
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
