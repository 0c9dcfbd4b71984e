#pragma once
// The rule that sends a group of rays to the packet walk: every direction within a small
// cone of the first ray's, and every origin near the first ray's. Measured (docs/layouts.md):
// primary and shadow rays of a 16 x 16 tile pass it and run faster as packets; random rays
// fail it and run faster one at a time. Per-ISA code.

#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

/// cos of the widest angle between a group's directions that still walks as a packet.
inline constexpr float kPacketMinCos = 0.99f;
/// The farthest a group's origins may lie from the first one's (flake units; the root's
/// radius is 1).
inline constexpr float kPacketMaxOriginDistance = 0.5f;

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
