#pragma once
// The rule that sends a group of rays to the packet walk: every direction within about 8
// degrees of the first ray's and every origin within 4 (the flake's scale) of its origin; or,
// whatever their directions, every origin near the first one's: within 1 (flake units) for a
// closest-hit walk, whose packet then hands its rays to single walks where few are left
// (nine_hand_off.h), within 32 leaf radii for an any-hit walk, whose packet goes to the end.
// Measured (docs/experiments.md): primary and shadow rays of a 16 x 16 tile pass the first
// test and run 1.5-2.5x faster as packets; random rays fail both and run 1.4-1.6x faster one
// at a time. An origin limit of 0.5 sent some shadow groups to the single walk, for nothing.
// The second test takes the balls scene's reflection rays, which leave neighbouring points:
// they start inside the same chain of bounds, which a packet opens once for all, and then
// part (2026-12-21: packets that split at 4 rays or fewer, for origins within 1, took
// level-6 reflection rays from 189 to 151 ms and level 8 from 338 to 315; splitting shadow
// packets gained nothing). Shared by flake-wide and flake-procedural. Per-ISA code.

#include "backends/common/ray_lanes.h"
#include "backends/common/walk_options.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// cos of the widest angle between a group's directions that still walks as a packet.
inline constexpr float kPacketMinCos = 0.99f;
/// The farthest a group's origins may lie from the first one's (flake units; the root's
/// radius is 1): far-apart origins with one direction still share the top families.
inline constexpr float kPacketMaxOriginDistance = 4.0f;
/// Closest-hit groups whose origins lie this near the first one's (flake units) walk as a
/// packet whatever their directions, handing their rays to single walks where they part
/// (kSingleAtMost).
inline constexpr float kPacketNearOrigins = 1.0f;
/// A packet of scattered rays goes on as single walks at a node where this many rays or
/// fewer are left: a quarter of the packet (4 of 16 measured best with AVX-512,
/// docs/experiments.md, 2026-12-21; 2 of 8 with AVX2 and 1 of 4 with SSE2 follow it, so that
/// a narrow packet still shares the top of its walk).
inline constexpr int kSingleAtMost = kWidth / 4;
/// Any-hit groups whose origins lie this many leaf radii apart or nearer walk as a packet
/// to the end, whatever their directions.
inline constexpr float kPacketNearLeafRadii = 32.0f;

/// How a group of rays is walked.
enum class GroupWalk {
    kSingle,        ///< ray by ray, from the group's shared first visits
    kPacket,        ///< a packet to the end
    kPacketSplits,  ///< a packet until few of its rays are left at a node
};

/// The squared origin spread under which a group walks as a packet whatever its
/// directions, for a flake whose leaves have radius `leaf_radius`: kPacketNearLeafRadii of
/// them for an any-hit walk, kPacketNearOrigins at every level for a closest-hit one.
template <bool AnyHit>
inline float packet_near_sq(float leaf_radius) {
    const float near = AnyHit ? kPacketNearLeafRadii * leaf_radius : kPacketNearOrigins;
    return near * near;
}

/// kPacket when every traceable ray of the group lies within both limits of the first one's;
/// when every origin lies within sqrt(near_sq) of the first one's, kPacketSplits for a
/// closest-hit walk and kPacket for an any-hit one; else kSingle. The same float operations
/// as a scalar dot3() per ray, W rays at a time.
template <bool AnyHit, int W>
inline GroupWalk coherence(const FloatRayLanes<W>& r, float near_sq) {
    if (!(r.traceable & 1u)) return GroupWalk::kSingle;
    const Floats<W> cos =
        r.dx * splat<W>(r.dx[0]) + r.dy * splat<W>(r.dy[0]) + r.dz * splat<W>(r.dz[0]);
    const Floats<W> ax = r.ox - splat<W>(r.ox[0]), ay = r.oy - splat<W>(r.oy[0]),
                    az = r.oz - splat<W>(r.oz[0]);
    const Floats<W> apart_sq = ax * ax + ay * ay + az * az;
    const unsigned apart = cmp_bits<Cmp::kLt, W>(cos, splat<W>(kPacketMinCos)) |
                           cmp_bits<Cmp::kGt, W>(apart_sq, splat<W>(kPacketMaxOriginDistance *
                                                                    kPacketMaxOriginDistance));
    if ((apart & r.traceable) == 0) return GroupWalk::kPacket;
    const unsigned far = cmp_bits<Cmp::kGt, W>(apart_sq, splat<W>(near_sq));
    if ((far & r.traceable) != 0) return GroupWalk::kSingle;
    return AnyHit ? GroupWalk::kPacket : GroupWalk::kPacketSplits;
}

/// How a group walks under the layout's walk option: always a packet (`packet`), never
/// (`single`), or, by default (`auto`), as coherence() says for a group of more than one ray
/// (`near_sq`: packet_near_sq() of the flake).
template <bool AnyHit, int W>
inline GroupWalk group_walk(WalkRule rule, const FloatRayLanes<W>& r, float near_sq) {
    if (rule == WalkRule::kPacket) return GroupWalk::kPacket;
    if (rule == WalkRule::kSingle || r.n < 2) return GroupWalk::kSingle;
    return coherence<AnyHit, W>(r, near_sq);
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
