#pragma once
// The rule that sends a group of rays to the packet walk: every direction within about 8
// degrees of the first ray's, every origin within 4 (the flake's scale) of its origin.
// Measured (docs/layouts.md): primary and shadow rays of a 16 x 16 tile pass it and run
// 1.5-2.5x faster as packets; random rays fail it and run 1.4-1.6x faster one at a time.
// An origin limit of 0.5 sent some shadow groups to the single walk, for nothing. Per-ISA
// code.

#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

/// cos of the widest angle between a group's directions that still walks as a packet.
inline constexpr float kPacketMinCos = 0.99f;
/// The farthest a group's origins may lie from the first one's (flake units; the root's
/// radius is 1): far-apart origins with one direction still share the top families.
inline constexpr float kPacketMaxOriginDistance = 4.0f;

inline bool coherent(const FloatRay* rays, int n) {
    const FloatRay& first = rays[0];
    if (!first.traceable) return false;
    for (int l = 1; l < n; ++l) {
        const FloatRay& r = rays[l];
        if (!r.traceable) continue;
        const glm::vec3 apart = r.origin - first.origin;
        if (dot3(r.direction, first.direction) < kPacketMinCos ||
            dot3(apart, apart) > kPacketMaxOriginDistance * kPacketMaxOriginDistance)
            return false;
    }
    return true;
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
