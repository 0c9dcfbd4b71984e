#pragma once
// core/sphere_test.h lane by lane: one ray against W centres, or W rays against one centre,
// in exactly the scalar test's operation order, so each lane's distance has the bits
// sphere_hit() gives. Include only from a per-ISA translation unit (see simd_lanes.h).

#include "backends/common/simd_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// project_center() for W lanes: f = o - c, b = -f.d and |f + b d|^2. The roots' f.f is
/// offset_sq_lanes(), worked out only where a sphere is met: kept beside these for every
/// child tested, it was five operations in 24 of a projection, for the few that meet one.
template <int W>
struct LaneProjection {
    Floats<W> along;    ///< b
    Floats<W> miss_sq;  ///< |f + b d|^2
};

template <int W>
inline LaneProjection<W> project_lanes(Floats<W> ox, Floats<W> oy, Floats<W> oz, Floats<W> dx,
                                       Floats<W> dy, Floats<W> dz, Floats<W> cx, Floats<W> cy,
                                       Floats<W> cz) {
    const Floats<W> fx = ox - cx, fy = oy - cy, fz = oz - cz;
    const Floats<W> b = -(fx * dx + fy * dy + fz * dz);
    const Floats<W> lx = fx + b * dx, ly = fy + b * dy, lz = fz + b * dz;
    return {b, lx * lx + ly * ly + lz * lz};
}

/// dot3(f, f) for f = o - c, as sphere_hit() computes it (the same f as project_lanes()).
template <int W>
inline Floats<W> offset_sq_lanes(Floats<W> ox, Floats<W> oy, Floats<W> oz, Floats<W> cx,
                                 Floats<W> cy, Floats<W> cz) {
    const Floats<W> fx = ox - cx, fy = oy - cy, fz = oz - cz;
    return fx * fx + fy * fy + fz * fz;
}

/// sphere_hit() without its final range check: the first-crossing candidate t of every lane
/// (meaningful where `radius_sq - miss_sq >= 0`, which the caller masks). The caller applies
/// t > tnear and its own t < closest (with ties to the lowest id).
template <int W>
inline Floats<W> sphere_t_lanes(const LaneProjection<W>& p, Floats<W> f_sq, Floats<W> radius_sq,
                                Floats<W> tnear) {
    const Floats<W> disc = radius_sq - p.miss_sq;
    const Floats<W> q = p.along + copysign_lanes<W>(sqrt_lanes<W>(disc), p.along);
    const Floats<W> c = f_sq - radius_sq;
    const Floats<W> t0 = c / q, t1 = q;
    const Ints<W> swap = t0 > t1;
    const Floats<W> lo = swap ? t1 : t0, hi = swap ? t0 : t1;
    return lo > tnear ? lo : hi;
}

/// segment_meets_ball()'s entry and exit distances, b -+ sqrt(bound_sq - miss_sq) (NaN lanes
/// where the ray passes outside, which every comparison rejects).
template <int W>
struct LaneSpan {
    Floats<W> entry, exit;
};

template <int W>
inline LaneSpan<W> ball_span_lanes(const LaneProjection<W>& p, Floats<W> bound_sq) {
    const Floats<W> disc = bound_sq - p.miss_sq;
    const Floats<W> half = sqrt_lanes<W>(disc);
    return {p.along - half, p.along + half};
}

/// segment_meets_ball() without the square root, for walks that need no entry distance, as
/// bits: disc = bound_sq - miss_sq >= 0, entry b - sqrt(disc) <= closest (a tie is kept: a
/// lower id may lie there) and exit b + sqrt(disc) > tnear, compared squared. Conservative
/// bounds make the rounding of either form harmless.
template <int W>
inline unsigned segment_meets_ball_bits(const LaneProjection<W>& p, Floats<W> disc,
                                        Floats<W> tnear, Floats<W> closest) {
    const Floats<W> zero = splat<W>(0.0f);
    const Floats<W> to_far = p.along - closest, to_near = tnear - p.along;
    return cmp_bits<Cmp::kGe, W>(disc, zero) &
           (cmp_bits<Cmp::kLe, W>(to_far, zero) |
            cmp_bits<Cmp::kLe, W>(to_far * to_far, disc)) &
           (cmp_bits<Cmp::kLt, W>(to_near, zero) |
            cmp_bits<Cmp::kLt, W>(to_near * to_near, disc));
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
