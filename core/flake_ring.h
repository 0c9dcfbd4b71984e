#pragma once
// The arithmetic that places a node's 9 children (SCENE.md, "Generation"), in double and in
// the 2005 operation order. The generator (place_children() in core/flake.cpp) and the
// procedural layout (backends/flake-procedural/, which places each family during its walk)
// both call these inline functions, so a child has the same bits wherever it is computed:
// the per-ISA walks are built with -ffp-contract=off like the rest, and IEEE sums, products,
// quotients and square roots round the same in every instruction set. Always inlined, so
// that no out-of-line copy built for one ISA stands in for another's (core/exact_math.h).

#include <array>
#include <cmath>
#include <cstddef>

#include <glm/vec3.hpp>

#include "core/exact_math.h"

namespace sphereflake::detail {

/// The two ring directions of a node: b1 is the axis with one component negated, then two
/// cross products with the normalised axis (they are orthogonal to it, not unit length).
struct RingFrame {
    glm::dvec3 b1, b2;
};

[[gnu::always_inline]] inline RingFrame ring_frame(const glm::dvec3& axis) {
    const glm::dvec3 n = normalize(axis);
    const double xx = n.x * n.x, yy = n.y * n.y, zz = n.z * n.z;
    glm::dvec3 b1;
    if ((xx != 1.0) & (yy != 1.0) & (zz != 1.0)) {
        b1 = n;
        if (yy > xx) {
            if (yy > zz)
                b1.y = -b1.y;
            else
                b1.z = -b1.z;
        } else if (zz > xx) {
            b1.z = -b1.z;
        } else {
            b1.x = -b1.x;
        }
    } else {
        b1 = glm::dvec3(n.z, n.x, n.y);  // an axis-aligned n; the classic scene never gets here
    }
    const glm::dvec3 b2 = cross(n, b1);
    return {cross(n, b2), b2};
}

/// What is the same at every node: the sines and cosines of the ring angles (the 2005
/// running angle starts at 0 at every node and takes the same nine values there) and each
/// child's lift along the axis (-0.2 on the lower ring of 6, 0.6 on the upper ring of 3).
struct RingAngles {
    std::array<double, 9> sin, cos, lift;
};

/// The ring angles, computed once with the very calls and steps of 2005 (core/flake.cpp).
const RingAngles& ring_angles();

/// ring_angles() as plain arrays aligned for the lane loads of code that places 8 children
/// a register at a time (backends/common/family_lanes.h).
struct RingTables {
    alignas(64) double sin[9], cos[9], lift[9];
};
RingTables ring_tables();

/// Child i's unit direction from its parent's centre (also the child's own axis), written
/// out per component for a scalar `T` (double: the generator) or a vector of doubles (a walk
/// placing several children at once in SIMD lanes, with `sqrt` its lane-wise square root):
/// normalize((axis * lift + b1 * sin) + b2 * cos) in exactly core/exact_math.h's order, so
/// every lane gets the bits the generator's scalar form gets.
template <typename T, typename Sqrt>
[[gnu::always_inline]] inline void child_direction_lanes(const glm::dvec3& axis,
                                                         const RingFrame& frame, T lift, T sin,
                                                         T cos, Sqrt&& sqrt, T& x, T& y, T& z) {
    const T vx = (axis.x * lift + frame.b1.x * sin) + frame.b2.x * cos;
    const T vy = (axis.y * lift + frame.b1.y * sin) + frame.b2.y * cos;
    const T vz = (axis.z * lift + frame.b1.z * sin) + frame.b2.z * cos;
    const T inverse = 1.0 / sqrt(vx * vx + vy * vy + vz * vz);
    x = vx * inverse, y = vy * inverse, z = vz * inverse;
}

/// child_direction_lanes() for one child, as the generator calls it.
[[gnu::always_inline]] inline glm::dvec3 child_direction(const glm::dvec3& axis,
                                                         const RingFrame& frame,
                                                         const RingAngles& ring,
                                                         std::size_t i) {
    glm::dvec3 d;
    child_direction_lanes(
        axis, frame, ring.lift[i], ring.sin[i], ring.cos[i],
        [](double v) { return std::sqrt(v); }, d.x, d.y, d.z);
    return d;
}

/// Child centre coordinate: the parent's plus `distance` (parent radius + child radius: they
/// touch) along the direction, for a scalar or a vector of doubles like the direction.
template <typename T>
[[gnu::always_inline]] inline T child_center_lanes(double center, T direction,
                                                   double distance) {
    return center + direction * distance;
}

/// child_center_lanes() for one child, as the generator calls it.
[[gnu::always_inline]] inline glm::dvec3 child_center(const glm::dvec3& center,
                                                      const glm::dvec3& direction,
                                                      double distance) {
    return {child_center_lanes(center.x, direction.x, distance),
            child_center_lanes(center.y, direction.y, distance),
            child_center_lanes(center.z, direction.z, distance)};
}

}  // namespace sphereflake::detail
