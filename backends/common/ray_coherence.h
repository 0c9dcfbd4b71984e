#pragma once
// The rule that sends a group of rays to the packet walk: every direction within about 8
// degrees of the first ray's, every origin within 4 (the flake's scale) of its origin.
// Measured (docs/experiments.md): primary and shadow rays of a 16 x 16 tile pass it and run
// 1.5-2.5x faster as packets; random rays fail it and run 1.4-1.6x faster one at a time.
// An origin limit of 0.5 sent some shadow groups to the single walk, for nothing. Shared by
// flake-wide and flake-procedural. Per-ISA code.

#include "backends/common/ray_lanes.h"
#include "backends/common/walk_options.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// cos of the widest angle between a group's directions that still walks as a packet.
inline constexpr float kPacketMinCos = 0.99f;
/// The farthest a group's origins may lie from the first one's (flake units; the root's
/// radius is 1): far-apart origins with one direction still share the top families.
inline constexpr float kPacketMaxOriginDistance = 4.0f;

/// True when every traceable ray of the group lies within both limits of the first one's;
/// the same float operations as a scalar dot3() per ray, W rays at a time.
template <int W>
inline bool coherent(const FloatRayLanes<W>& r) {
    if (!(r.traceable & 1u)) return false;
    const Floats<W> cos =
        r.dx * splat<W>(r.dx[0]) + r.dy * splat<W>(r.dy[0]) + r.dz * splat<W>(r.dz[0]);
    const Floats<W> ax = r.ox - splat<W>(r.ox[0]), ay = r.oy - splat<W>(r.oy[0]),
                    az = r.oz - splat<W>(r.oz[0]);
    const Floats<W> apart_sq = ax * ax + ay * ay + az * az;
    const unsigned apart = cmp_bits<Cmp::kLt, W>(cos, splat<W>(kPacketMinCos)) |
                           cmp_bits<Cmp::kGt, W>(apart_sq, splat<W>(kPacketMaxOriginDistance *
                                                                    kPacketMaxOriginDistance));
    return (apart & r.traceable) == 0;
}

/// Whether a group walks as a packet under the layout's walk option: always (`packet`),
/// never (`single`), or, by default (`auto`), when it has more than one ray and they are
/// coherent().
template <int W>
inline bool walks_as_packet(WalkRule rule, const FloatRayLanes<W>& r) {
    return rule == WalkRule::kPacket || (rule == WalkRule::kAuto && r.n > 1 && coherent<W>(r));
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
