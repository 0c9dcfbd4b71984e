#pragma once
// A packet of kWidth rays (16 with AVX-512, 8 with AVX2, 4 with SSE2) through a 9-ary flake,
// one ray per lane, written once for every family source (family_source.h: stored or placed
// centres) and hit rule (packet_sinks.h). Each family is opened once for the whole packet;
// a beam test (packet_beam.h) skips the children no ray of the packet can come near (a
// packet of scattered rays, which comes near nearly all of them, tests all nine); the
// others are taken a phase at a time, as a single visit takes them (family_visit.h): every
// child's full-width projection and sphere test, the hits, then every child's bound test, so
// each lane does exactly the single walk's tests and the answers are its bits (an any-hit
// packet takes the bound tests with the projections, which gives the same bits: see the
// visit). A closest-hit packet's pushed child keeps every ray's squared entry test and the
// mask of rays that met its bound; when it is popped, rays whose closest hit is nearer drop
// out. An any-hit packet's keeps only the mask. Per-ISA code.

#include <cstdint>
#include <type_traits>

#include "backends/common/family_visit.h"
#include "backends/common/nine_hand_off.h"
#include "backends/common/packet_beam.h"
#include "backends/common/packet_sinks.h"
#include "backends/common/ray_coherence.h"
#include "backends/common/sphere_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// A node still to visit by some rays of the packet.
template <int W, typename Node>
struct PacketEntry {
    // Each ray's b and bound_sq - miss_sq for the node's bound (meaningful where in `rays`):
    // the single walk's entry test, squared, so that no lane takes a square root for it.
    Floats<W> along, disc;
    unsigned rays;  ///< the rays that met the bound
    float key;      ///< the first such ray's b: the packet's visiting order
    Node node;
    std::int32_t depth;
};

/// A node still to visit by some rays of an any-hit packet. It needs no entry distances: a
/// ray not yet blocked keeps tfar as its closest hit, so a bound it met when the node was
/// pushed is still within its segment when the node is popped.
template <typename Node>
struct AnyHitEntry {
    unsigned rays;  ///< the rays that met the bound
    Node node;
    std::int32_t depth;
};

/// Walks the rays of `r` through `source`'s flake; `hits` takes what each finds. A
/// closest-hit packet that `Splits` hands its rays to single walks at a node where
/// kSingleAtMost or fewer are left (nine_hand_off.h). The choice is made at compile time: a
/// test in the loop, never taken, made coherent packets 7% slower (primary rays).
template <bool AnyHit, bool Count, bool Splits, int W, typename Source, typename Hits>
void walk_packet(Source& source, const FloatRayLanes<W>& r, Hits& hits,
                 TraversalCounts* counts) {
    static_assert(!(AnyHit && Splits), "only closest-hit packets split (ray_coherence.h)");
    using Id = typename Source::Id;
    using Node = typename Source::Node;
    using Entry = std::conditional_t<AnyHit, AnyHitEntry<Node>, PacketEntry<W, Node>>;
    if constexpr (Count) ++counts->packets;
    const UInts<W> zero_u{};
    // Lanes without a ray to trace get an empty segment, so they meet nothing (their
    // coordinates are zeros: to_float_rays() leaves them so).
    const Ints<W> traced = (lane_bits<W>() & r.traceable) != zero_u;
    const Floats<W> ox = r.ox, oy = r.oy, oz = r.oz, dx = r.dx, dy = r.dy, dz = r.dz;
    const Floats<W> tnear = traced ? r.tnear : splat<W>(INFINITY);
    Floats<W> closest = traced ? r.tfar : splat<W>(-INFINITY);
    unsigned live = (r.n >= 32 ? 0u : 1u << r.n) - 1;  // untraceable ones fail the bound test

    // The root sphere (id 0), then the root's bound, for every lane.
    const glm::vec3 centre = source.root_center();
    const LaneProjection<W> root = project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(centre.x),
                                                    splat<W>(centre.y), splat<W>(centre.z));
    const Floats<W> root_r_sq = splat<W>(source.depth(0).radius_sq);
    if (const unsigned within =
            cmp_bits<Cmp::kGe, W>(root_r_sq - root.miss_sq, splat<W>(0.0f)) & live) {
        const Floats<W> f_sq = offset_sq_lanes<W>(ox, oy, oz, splat<W>(centre.x),
                                                  splat<W>(centre.y), splat<W>(centre.z));
        const Floats<W> t = sphere_t_lanes<W>(root, f_sq, root_r_sq, tnear);
        if (hits.template offer<AnyHit>(within, t, tnear, Id(0), centre, 0, closest, live))
            return;
    }
    if (source.level() == 1) return;
    {
        const LaneSpan<W> span = ball_span_lanes<W>(root, splat<W>(source.depth(0).bound_sq));
        live &= mask_bits<W>((span.entry < closest) & (span.exit > tnear));
    }
    if (!live) return;

    // Scattered rays (a packet that splits) pass near every child of nearly every family
    // they visit (93% at level 6): they test all nine without the beam (docs/experiments.md).
    const PacketBeam beam = Splits ? PacketBeam{} : packet_beam<W>(r, traced);
    Entry stack[9 * Source::kMaxLevel + 1];
    int top = 0;
    if constexpr (AnyHit)
        stack[top++] = Entry{live, source.root(), 0};
    else
        stack[top++] = Entry{tnear, splat<W>(INFINITY), live, 0.0f, source.root(), 0};
    while (top > 0) {
        // The popped slot is read here, before any push can overwrite it; what the visit
        // needs later (the node, its depth) is copied out.
        const Entry& popped = stack[--top];
        unsigned active = popped.rays & live;
        if constexpr (!AnyHit) {
            // Rays whose closest hit lies before the bound's entry drop out: b - sqrt(disc) >
            // closest, squared as in the single walk (a tie is kept: a lower id may lie
            // there).
            const Floats<W> to_far = popped.along - closest;
            active &= ~(cmp_bits<Cmp::kGt, W>(to_far, splat<W>(0.0f)) &
                        cmp_bits<Cmp::kGt, W>(to_far * to_far, popped.disc));
        }
        if (!active) continue;
        if constexpr (Splits) {
            if (__builtin_popcount(active) <= kSingleAtMost) {
                walk_singly<Count>(source, r, popped, active, hits, closest, counts);
                continue;
            }
        }
        const typename Source::Node node = popped.node;
        const int depth = popped.depth + 1;  // the children's depth
        const auto& child = source.depth(depth);
        const bool inner = depth + 1 < source.level();
        const auto family = source.open(node, depth - 1);
        const unsigned near_children =
            Splits ? 0x1ffu
                   : beam_meets_family<W>(
                         beam,
                         [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                             family.centres(c, x, y, z);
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
        // In phases, each a loop over a mask of children: every child's projection and
        // sphere test, then the spheres met, then every child's bound test against the
        // closest hit after them (as a single visit does), then the pushes. Taken a child at
        // a time, the branches on "some ray meets the sphere" and "some ray meets the bound"
        // went either way, missed one time in four (docs/experiments.md, session 17).
        // An any-hit walk takes the bound tests in the first phase: a ray's closest hit is
        // its tfar until a sphere blocks it, and a blocked ray leaves `live`, so testing
        // before the spheres and keeping the rays still live after them gives the same
        // answers, one loop fewer (docs/experiments.md, 2026-12-22, session 23).
        LaneProjection<W> proj[9];
        unsigned within[9], met = 0;
        unsigned meets[9], entered = 0;
        for (unsigned near = near_children; near; near &= near - 1) {
            const int j = __builtin_ctz(near);
            const glm::vec3 c = family.centre(j);
            proj[j] = project_lanes<W>(ox, oy, oz, dx, dy, dz, splat<W>(c.x), splat<W>(c.y),
                                       splat<W>(c.z));
            // As bits (a compare straight into a mask register): most children are missed
            // by the whole packet, and only those met build a vector mask.
            within[j] =
                cmp_bits<Cmp::kGe, W>(radius_sq - proj[j].miss_sq, splat<W>(0.0f)) & active;
            met |= unsigned(within[j] != 0) << j;
            if constexpr (AnyHit) {
                if (inner) {
                    meets[j] = segment_meets_ball_bits<W>(proj[j], bound_sq - proj[j].miss_sq,
                                                          tnear, closest) &
                               active;
                    entered |= unsigned(meets[j] != 0) << j;
                }
            }
        }
        for (; met; met &= met - 1) {
            const int j = __builtin_ctz(met);
            const glm::vec3 c = family.centre(j);
            const Floats<W> f_sq =
                offset_sq_lanes<W>(ox, oy, oz, splat<W>(c.x), splat<W>(c.y), splat<W>(c.z));
            const Floats<W> t = sphere_t_lanes<W>(proj[j], f_sq, radius_sq, tnear);
            const Id id = family.first_id + Id(j) * child.id_step;
            if (hits.template offer<AnyHit>(within[j], t, tnear, id, c, depth, closest, live))
                return;
        }
        if (!inner) continue;
        if constexpr (AnyHit) {
            // In child order (push_pending()), the rays a sphere blocked taken out.
            for (; entered; entered &= entered - 1) {
                const int j = __builtin_ctz(entered);
                if (const unsigned rays = meets[j] & live)
                    stack[top++] = Entry{rays, family.child(j), depth};
            }
        } else {
            const auto disc = [&](int j) { return bound_sq - proj[j].miss_sq; };
            for (unsigned near = near_children; near; near &= near - 1) {
                const int j = __builtin_ctz(near);
                meets[j] = segment_meets_ball_bits<W>(proj[j], disc(j), tnear, closest) &
                           active & live;
                entered |= unsigned(meets[j] != 0) << j;
            }
            const int base = top;
            for (; entered; entered &= entered - 1) {
                const int j = __builtin_ctz(entered);
                const Entry pending{proj[j].along,   disc(j),
                                    meets[j],        proj[j].along[__builtin_ctz(meets[j])],
                                    family.child(j), depth};
                push_sorted(stack, base, top, pending, &Entry::key);
            }
        }
    }
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
