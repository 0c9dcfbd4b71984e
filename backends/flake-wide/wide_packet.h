#pragma once
// A packet of kWidth rays (16 with AVX-512, 8 with AVX2, 4 with SSE2) through the wide flake:
// one ray per lane, the 9 children of a family taken one after the other, so coherent rays
// share every family load and each lane does exactly the single walk's tests. A pushed child
// keeps the entry distance of every ray that met its bound; when it is popped, rays whose
// closest hit is already nearer drop out. Per-ISA code.

#include <algorithm>
#include <cstdint>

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

/// The packet as one beam: a reference ray (a traced lane's) and how far any other traced
/// ray's origin and direction lie from it. If a point c is farther than reach + spread(c)
/// from the reference ray's line, with spread(c) = origin_gap + (|c - o| + origin_gap) *
/// direction_gap, no ray of the packet passes within reach of c: along any ray i, at the
/// parameter t of its closest approach (|t| <= |c - o_i|), |(o_i + t d_i) - (o + t d)| <=
/// |o_i - o| + |t| |d_i - d|. So a family's children beyond it can be skipped for the whole
/// packet, tested 9 at a time, where every ray would have tested each of them.
template <int W>
struct PacketBeam {
    float ox, oy, oz, dx, dy, dz;
    float origin_gap, direction_gap;  ///< maxima over the traced rays, rounded up
};

template <int W>
inline PacketBeam<W> packet_beam(const FloatRayLanes<W>& r, Ints<W> traced) {
    const int l = __builtin_ctz(r.traceable);
    PacketBeam<W> beam{r.ox[l], r.oy[l], r.oz[l], r.dx[l], r.dy[l], r.dz[l], 0.0f, 0.0f};
    const auto gap = [&](Floats<W> x, Floats<W> y, Floats<W> z, float x0, float y0, float z0) {
        const Floats<W> ax = x - splat<W>(x0), ay = y - splat<W>(y0), az = z - splat<W>(z0);
        const Floats<W> g = sqrt_lanes<W>(ax * ax + ay * ay + az * az);
        float most = 0.0f;
        for (int i = 0; i < W; ++i)
            if (traced[i]) most = std::max(most, g[i]);
        return most;
    };
    // Rounded up by far more than the few ulps of the float arithmetic above.
    constexpr float kSlack = 1.001f;
    beam.origin_gap = gap(r.ox, r.oy, r.oz, beam.ox, beam.oy, beam.oz) * kSlack;
    beam.direction_gap = gap(r.dx, r.dy, r.dz, beam.dx, beam.dy, beam.dz) * kSlack;
    return beam;
}

/// Bit j: some ray of the beam may pass within `reach` of child j of `fam`. The margin
/// (1e-4 of the distances involved, plus 1e-5) covers the float rounding of this test and
/// of the rays' own tests (a few ulps of those distances, about 1e-6 of them) many times.
template <int W>
inline unsigned beam_meets_children(const PacketBeam<W>& beam, const Family& fam, float reach) {
    constexpr int kChunks = (9 + W - 1) / W;
    unsigned bits = 0;
    for (int c = 0; c < kChunks; ++c) {
        const int count = std::min(W, 9 - c * W);
        const Floats<W> fx = load_first<W>(fam.x + c * W, count) - splat<W>(beam.ox),
                        fy = load_first<W>(fam.y + c * W, count) - splat<W>(beam.oy),
                        fz = load_first<W>(fam.z + c * W, count) - splat<W>(beam.oz);
        const Floats<W> b =
            fx * splat<W>(beam.dx) + fy * splat<W>(beam.dy) + fz * splat<W>(beam.dz);
        const Floats<W> lx = fx - b * splat<W>(beam.dx), ly = fy - b * splat<W>(beam.dy),
                        lz = fz - b * splat<W>(beam.dz);
        const Floats<W> miss_sq = lx * lx + ly * ly + lz * lz;
        const Floats<W> far =
            sqrt_lanes<W>(fx * fx + fy * fy + fz * fz) + splat<W>(beam.origin_gap);
        const Floats<W> allowed = splat<W>(reach + beam.origin_gap + 1e-5f) +
                                  far * splat<W>(beam.direction_gap + 1e-4f) +
                                  splat<W>(1e-4f * reach);
        const unsigned near = cmp_bits<Cmp::kLe, W>(miss_sq, allowed * allowed);
        bits |= (near & ((1u << count) - 1)) << (c * W);
    }
    return bits;
}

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

    const PacketBeam<W> beam = packet_beam<W>(r, traced);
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
        const unsigned near_children = beam_meets_children<W>(beam, fam, child.reach);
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
