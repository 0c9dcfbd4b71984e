#pragma once
// The arithmetic of SPD's placement (SPD-BALLS.md, "Construction"), in double, written once
// for the generator and for the code that places a family in SIMD lanes (family_lanes.h),
// as core/flake_ring.h is for the 2005 rule: a child has the same bits wherever it is
// computed (-ffp-contract=off, IEEE operations). Always inlined for the same reason as
// core/exact_math.h.

#include <array>
#include <cmath>

#include <glm/vec3.hpp>

#include "core/exact_math.h"

namespace sphereflake::detail {

/// The shortest rotation taking +Z to a node's axis d, as a matrix applied to column
/// vectors (child direction = M o): the identity when d.z >= 0.9999, the turn by pi about Y
/// when d.z <= -0.9999 (SPD's thresholds), otherwise the turn by acos(d.z) about
/// normalize(-d.y, d.x, 0), with cos = d.z and sin = sqrt(1 - d.z^2) (d is not renormalised,
/// as SPD does not).
struct SpdFrame {
    double m00, m01, m02, m10, m11, m12, m20, m21, m22;
};

[[gnu::always_inline]] inline SpdFrame spd_frame(const glm::dvec3& d) {
    if (d.z >= 0.9999) return {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (d.z <= -0.9999) return {-1, 0, 0, 0, 1, 0, 0, 0, -1};
    const glm::dvec3 u = normalize(glm::dvec3(-d.y, d.x, 0.0));
    const double c = d.z, s = std::sqrt(1.0 - c * c), k = 1.0 - c;
    return {u.x * u.x + (1.0 - u.x * u.x) * c,
            u.x * u.y * k,
            u.y * s,
            u.x * u.y * k,
            u.y * u.y + (1.0 - u.y * u.y) * c,
            -u.x * s,
            -u.y * s,
            u.x * s,
            c};
}

/// SPD's 9 unit directions o[i], in its order: for k = 0, 1, 2, index 3k at azimuth
/// 45 + 120k degrees and elevation asin(sqrt(2/3)), 3k + 1 and 3k + 2 on the equator at
/// azimuth 15 + 120k and 75 + 120k. Aligned for lane loads.
struct SpdDirections {
    alignas(64) double x[9], y[9], z[9];
};

/// Computed once (core/flake.cpp).
const SpdDirections& spd_directions();

/// Child i's centre and axis, for a scalar `T` (double: the generator) or a vector of
/// doubles (lanes of children): direction M o, centre direction * distance + centre, axis
/// (centre - parent centre) / distance, in this order (SPD's; the axis is not renormalised).
template <typename T>
[[gnu::always_inline]] inline void spd_child_lanes(const SpdFrame& f, T ox, T oy, T oz,
                                                   const glm::dvec3& center, double distance,
                                                   T& cx, T& cy, T& cz, T& ax, T& ay, T& az) {
    const T dx = (f.m00 * ox + f.m01 * oy) + f.m02 * oz;
    const T dy = (f.m10 * ox + f.m11 * oy) + f.m12 * oz;
    const T dz = (f.m20 * ox + f.m21 * oy) + f.m22 * oz;
    cx = dx * distance + center.x, cy = dy * distance + center.y, cz = dz * distance + center.z;
    ax = (cx - center.x) / distance, ay = (cy - center.y) / distance,
    az = (cz - center.z) / distance;
}

}  // namespace sphereflake::detail
