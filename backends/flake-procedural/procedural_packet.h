#pragma once
// A packet of kWidth rays (16 with AVX-512, 8 with AVX2, 4 with SSE2) through the procedural
// flake: one ray per lane, each family placed once for the whole packet (the placement, a
// square root and a division per child, is most of a single ray's visit), then its 9
// children taken one after the other, each a full-width projection, sphere test and bound
// test over the packet's rays, as flake-wide's packet walk (wide_packet.h) does with stored
// centres. A pushed child keeps every ray's squared entry test and the mask of rays that met
// its bound; when it is popped, rays whose closest hit is nearer drop out. Every lane does
// exactly the single walk's tests, so the answers are the same bits. Per-ISA code.

#include <cstdint>

#include "backends/common/packet_beam.h"
#include "backends/flake-procedural/procedural_single.h"

namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS {

/// A node still to visit by some rays of the packet: lane `lane` of the family at `depth`.
template <int W>
struct PacketEntry {
    // Each ray's b and bound_sq - miss_sq for the node's bound (meaningful where in `rays`):
    // flake-wide's squared entry test, so both walk the same families.
    Floats<W> along, disc;
    unsigned rays;  ///< the rays that met the bound
    float key;      ///< the first such ray's b: the packet's visiting order
    std::int32_t depth, lane;
};

/// The answers of one packet, lane by lane (kNoSphere: a miss).
template <int W>
struct PacketFound {
    float t[W];
    SphereId id[W];
    glm::vec3 center[W];  ///< the sphere's float centre
    int depth[W];
};

/// Walks the rays of `r` (ray l ignores `ignore[l]`) and returns what each found.
template <bool AnyHit, bool Count, int W = kWidth>
PacketFound<W> walk_packet(const ProceduralScene& s, const FloatRayLanes<W>& r,
                           const SphereId* ignore, TraversalCounts* counts) {
    PacketFound<W> found;
    for (int l = 0; l < W; ++l) found.id[l] = kNoSphere, found.t[l] = 0.0f;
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
    unsigned live = (r.n >= 32 ? 0u : 1u << r.n) - 1;  // untraceable ones fail the bound test

    // Takes lane l's hit at t on sphere `id` (centre c, depth d) when better() says so.
    const auto offer = [&](int l, float t, SphereId id, const glm::vec3& c, int d) {
        if (id == ignore[l]) return;
        const bool nearer = t < closest[l];
        if (!nearer && !(t == closest[l] && found.id[l] != kNoSphere && id < found.id[l]))
            return;
        found.t[l] = t, found.id[l] = id, found.center[l] = c, found.depth[l] = d;
        if constexpr (AnyHit) {
            live &= ~(1u << l);
            closest[l] = -INFINITY;
        } else {
            closest[l] = t;
        }
    };

    // The root sphere (id 0) and the root's bound, for every lane: start() of the single walk.
    const LaneProjection<W> root = project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(0.0f),
                                                    splat<W>(0.0f), splat<W>(0.0f));
    const Floats<W> root_r_sq = splat<W>(s.depths[0].radius_sq);
    if (unsigned within =
            cmp_bits<Cmp::kGe, W>(root_r_sq - root.miss_sq, splat<W>(0.0f)) & live) {
        const Floats<W> t = sphere_t_lanes<W>(root, root_r_sq, tnear);
        within &= cmp_bits<Cmp::kGt, W>(t, tnear) & cmp_bits<Cmp::kLt, W>(t, closest);
        for (; within; within &= within - 1) {
            const int l = __builtin_ctz(within);
            offer(l, t[l], 0, glm::vec3(0.0f), 0);
        }
    }
    if (s.level == 1) return found;
    {
        const LaneSpan<W> span = ball_span_lanes<W>(root, splat<W>(s.depths[0].bound_sq));
        live &= mask_bits<W>((span.entry < closest) & (span.exit > tnear));
    }
    if (!live) return found;

    PlacedFamily families[kMaxProceduralLevel];  // as the single walk's (procedural_single.h)
    families[0].cx[0] = families[0].cy[0] = families[0].cz[0] = 0.0;
    families[0].ax[0] = s.root_axis.x, families[0].ay[0] = s.root_axis.y;
    families[0].az[0] = s.root_axis.z, families[0].first_id = 0;
    const PacketBeam beam = packet_beam<W>(r, traced);
    PacketEntry<W> stack[kStackSize];
    int top = 0;
    stack[top++] = PacketEntry<W>{tnear, splat<W>(INFINITY), live, 0.0f, 0, 0};
    while (top > 0) {
        const PacketEntry<W> e = stack[--top];
        // Rays whose closest hit lies before the bound's entry drop out (squared, a tie kept).
        const Floats<W> to_far = e.along - closest;
        const unsigned beyond = cmp_bits<Cmp::kGt, W>(to_far, splat<W>(0.0f)) &
                                cmp_bits<Cmp::kGt, W>(to_far * to_far, e.disc);
        const unsigned active = e.rays & live & ~beyond;
        if (!active) continue;
        const int depth = e.depth + 1;  // the children's depth
        const ProceduralDepth& child = s.depths[static_cast<std::size_t>(depth)];
        const bool inner = depth + 1 < s.level;
        // Place the family once for every ray of the packet.
        FloatFamily f;
        const PlacedFamily& placed = place_child_family(s, families, e.depth, e.lane, f);
        const unsigned near_children = beam_meets_family<W>(
            beam,
            [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                x = f.x[c], y = f.y[c], z = f.z[c];
            },
            child.reach);
        if constexpr (Count) {  // as flake-wide's packet walk counts (wide_packet.h)
            const auto rays_here = static_cast<unsigned>(__builtin_popcount(active));
            const auto tested = static_cast<unsigned>(__builtin_popcount(near_children));
            ++counts->packet_nodes;
            counts->nodes += rays_here;
            counts->sphere_tests += tested * rays_here;
            counts->bound_tests += 9 + (inner ? tested * rays_here : 0);
        }

        const Ints<W> on = (lane_bit & active) != zero_u;
        const Floats<W> radius_sq = splat<W>(child.radius_sq),
                        bound_sq = splat<W>(child.bound_sq);
        const int base = top;
        for (unsigned near = near_children; near; near &= near - 1) {
            const int j = __builtin_ctz(near);
            const glm::vec3 c(f.x[j / W][j % W], f.y[j / W][j % W], f.z[j / W][j % W]);
            const LaneProjection<W> p = project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(c.x),
                                                         splat<W>(c.y), splat<W>(c.z));
            const Ints<W> within = on & (radius_sq - p.miss_sq >= splat<W>(0.0f));
            if (mask_bits<W>(within)) {
                const Floats<W> t = sphere_t_lanes<W>(p, radius_sq, tnear);
                // better()'s candidates; the lanes that pass take it one by one (hits are
                // rare next to tests, and ids and ignored spheres are 64-bit).
                unsigned candidates =
                    mask_bits<W>(within & (t > tnear) & (t <= closest)) & live;
                const SphereId id = placed.first_id + SphereId(j) * child.id_step;
                for (; candidates; candidates &= candidates - 1) {
                    const int l = __builtin_ctz(candidates);
                    offer(l, t[l], id, c, depth);
                }
                if (AnyHit && !live) return found;
            }
            if (!inner) continue;
            const Floats<W> disc = bound_sq - p.miss_sq;
            const unsigned meets =
                segment_meets_ball_bits<W>(p, disc, tnear, closest) & active & live;
            if (!meets) continue;
            const PacketEntry<W> child_entry{
                p.along, disc, meets, p.along[__builtin_ctz(meets)], depth, j};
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

}  // namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS
