#pragma once
// The rule that sends a group of rays to the packet walk: every direction within about 8
// degrees of the first ray's and every origin within 4 (the flake's scale) of its origin; or,
// whatever their directions, every origin within 32 leaf radii of the first one's.
// Measured (docs/experiments.md): primary and shadow rays of a 16 x 16 tile pass the first
// test and run 1.5-2.5x faster as packets; random rays fail both and run 1.4-1.6x faster one
// at a time. An origin limit of 0.5 sent some shadow groups to the single walk, for nothing.
// The second test takes the balls scene's reflection rays that leave one sphere or its
// neighbours: they start inside the same chain of bounds, which a packet opens once for all
// (docs/experiments.md, 2026-12-19 and 2026-12-20: faster than without the test on every balls
// row measured, and 32 leaf radii 14% faster than 8 on level-6 reflection rays). Shared by
// flake-wide and flake-procedural. Per-ISA code.

#include "backends/common/ray_lanes.h"
#include "backends/common/walk_options.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// cos of the widest angle between a group's directions that still walks as a packet.
inline constexpr float kPacketMinCos = 0.99f;
/// The farthest a group's origins may lie from the first one's (flake units; the root's
/// radius is 1): far-apart origins with one direction still share the top families.
inline constexpr float kPacketMaxOriginDistance = 4.0f;
/// Origins this many leaf radii apart or nearer walk as a packet whatever their directions.
/// Measured at 4, 8, 16, 32 and 64 (docs/experiments.md, 2026-12-19 and 2026-12-20): 32 was
/// 14% faster than 8 on level-6 reflection rays and within the noise of it on level-8 and
/// level-9 reflection rays and on balls renders; 64 was about as fast at level 6 and 2-3%
/// slower at level 9.
inline constexpr float kPacketNearLeafRadii = 32.0f;

/// The squared origin spread under which a group walks as a packet whatever its directions,
/// for a flake whose leaves have radius `leaf_radius`.
inline float packet_near_sq(float leaf_radius) {
    const float near = kPacketNearLeafRadii * leaf_radius;
    return near * near;
}

/// True when every traceable ray of the group lies within both limits of the first one's, or
/// every origin within sqrt(near_sq) of the first one's; the same float operations as a
/// scalar dot3() per ray, W rays at a time.
template <int W>
inline bool coherent(const FloatRayLanes<W>& r, float near_sq) {
    if (!(r.traceable & 1u)) return false;
    const Floats<W> cos =
        r.dx * splat<W>(r.dx[0]) + r.dy * splat<W>(r.dy[0]) + r.dz * splat<W>(r.dz[0]);
    const Floats<W> ax = r.ox - splat<W>(r.ox[0]), ay = r.oy - splat<W>(r.oy[0]),
                    az = r.oz - splat<W>(r.oz[0]);
    const Floats<W> apart_sq = ax * ax + ay * ay + az * az;
    const unsigned apart = cmp_bits<Cmp::kLt, W>(cos, splat<W>(kPacketMinCos)) |
                           cmp_bits<Cmp::kGt, W>(apart_sq, splat<W>(kPacketMaxOriginDistance *
                                                                    kPacketMaxOriginDistance));
    const unsigned far = cmp_bits<Cmp::kGt, W>(apart_sq, splat<W>(near_sq));
    return (apart & r.traceable) == 0 || (far & r.traceable) == 0;
}

/// Whether a group walks as a packet under the layout's walk option: always (`packet`),
/// never (`single`), or, by default (`auto`), when it has more than one ray and they are
/// coherent() (`near_sq`: packet_near_sq() of the flake).
template <int W>
inline bool walks_as_packet(WalkRule rule, const FloatRayLanes<W>& r, float near_sq) {
    return rule == WalkRule::kPacket ||
           (rule == WalkRule::kAuto && r.n > 1 && coherent<W>(r, near_sq));
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
