#pragma once
// core/float_ray.h's to_float_ray() for W rays at once: the double rays of a batch loaded into
// lanes and turned into float lanes with its exact operations (the way back, to_double_hit(),
// is found_lanes.h). Same bits as the scalar form (plain IEEE lane arithmetic, no
// contraction); what changes is that W rays share each instruction. Measured
// (docs/experiments.md): done one ray at a time, the two conversions took more of a level-6
// primary trace than the packet walk itself. Per-ISA code (see simd_lanes.h).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "backends/common/double_lanes.h"
#include "core/float_ray.h"
#include "core/ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// The double rays of one group, lane by lane; lanes from n on repeat ray n - 1.
template <int W>
struct RayLanes {
    double ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], tnear[W], tfar[W];
};

/// The float rays of one group: to_float_ray() of each lane.
template <int W>
struct FloatRayLanes {
    Floats<W> ox, oy, oz, dx, dy, dz, tnear, tfar;
    double t_base[W];
    UInts<W> ignore;
    unsigned traceable;  ///< bit l: lane l is a ray to trace (lanes from n on are not)
    int n;

    /// Lane l as the scalar FloatRay, for walks that take one ray at a time.
    FloatRay ray(int l) const {
        FloatRay r{};
        r.ignore_sphere = ignore[l];
        r.traceable = (traceable >> l & 1u) != 0;
        if (!r.traceable) return r;
        r.origin = {ox[l], oy[l], oz[l]};
        r.direction = {dx[l], dy[l], dz[l]};
        r.tnear = tnear[l], r.tfar = tfar[l], r.t_base = t_base[l];
        return r;
    }
};

/// Lane l of register `c` holds ray c * kDoubleWidth + l of the group.
inline Longs lane_numbers(int c) {
    Longs index;
    for (int l = 0; l < kDoubleWidth; ++l) index[l] = c * kDoubleWidth + l;
    return index;
}

/// Fields 2p and 2p + 1 of a register of rays (the pairs (ox, oy), (oz, dx), (dy, dz),
/// (tnear, tfar)), read as 16-byte pairs and put in lanes by one unpack: the even rays' pairs
/// fill one register and the odd rays' another, so that unpacking their low and high halves
/// gives field 2p and field 2p + 1 of every ray in order. Measured against a gather per field
/// (docs/experiments.md, 2026-12-20): the gathers were 7% of a level-5 balls render.
inline void load_field_pair(const Ray* const* ray, std::size_t offset, Doubles& even_field,
                            Doubles& odd_field) {
    const auto pair = [&](int k) {
        return _mm_loadu_pd(
            reinterpret_cast<const double*>(reinterpret_cast<const char*>(ray[k]) + offset));
    };
#if defined(__AVX512F__)
    const auto four = [&](int k0) {
        __m512d v = _mm512_zextpd128_pd512(pair(k0));
        v = _mm512_insertf64x2(v, pair(k0 + 2), 1);
        v = _mm512_insertf64x2(v, pair(k0 + 4), 2);
        return _mm512_insertf64x2(v, pair(k0 + 6), 3);
    };
    // The masked unpacks, for the reason sqrt_doubles() gives.
    const __m512d a = four(0), b = four(1);
    even_field = reinterpret_cast<Doubles>(_mm512_maskz_unpacklo_pd(0xff, a, b));
    odd_field = reinterpret_cast<Doubles>(_mm512_maskz_unpackhi_pd(0xff, a, b));
#elif defined(__AVX__)
    const auto two = [&](int k0) {
        return _mm256_insertf128_pd(_mm256_zextpd128_pd256(pair(k0)), pair(k0 + 2), 1);
    };
    const __m256d a = two(0), b = two(1);
    even_field = reinterpret_cast<Doubles>(_mm256_unpacklo_pd(a, b));
    odd_field = reinterpret_cast<Doubles>(_mm256_unpackhi_pd(a, b));
#else
    const __m128d a = pair(0), b = pair(1);
    even_field = reinterpret_cast<Doubles>(_mm_unpacklo_pd(a, b));
    odd_field = reinterpret_cast<Doubles>(_mm_unpackhi_pd(a, b));
#endif
}

template <int W>
inline RayLanes<W> load_rays(const Ray* rays, int n, UInts<W>& ignore) {
    static_assert(std::is_standard_layout_v<Ray>);
    static_assert(offsetof(Ray, origin.y) == offsetof(Ray, origin.x) + 8 &&
                      offsetof(Ray, direction.x) == offsetof(Ray, origin.z) + 8 &&
                      offsetof(Ray, direction.z) == offsetof(Ray, direction.y) + 8 &&
                      offsetof(Ray, tfar) == offsetof(Ray, tnear) + 8,
                  "load_field_pair() reads the fields two at a time");
    RayLanes<W> r;
    for (int c = 0; c < W / kDoubleWidth; ++c) {
        // Lane l is ray min(c * kDoubleWidth + l, n - 1): never a read past the batch, and
        // lanes from n on are masked off afterwards.
        const Ray* ray[kDoubleWidth];
        for (int l = 0; l < kDoubleWidth; ++l)
            ray[l] = rays + std::min(c * kDoubleWidth + l, n - 1);
        Doubles even, odd;
        load_field_pair(ray, offsetof(Ray, origin.x), even, odd);
        put_chunk(r.ox, c, even), put_chunk(r.oy, c, odd);
        load_field_pair(ray, offsetof(Ray, origin.z), even, odd);
        put_chunk(r.oz, c, even), put_chunk(r.dx, c, odd);
        load_field_pair(ray, offsetof(Ray, direction.y), even, odd);
        put_chunk(r.dy, c, even), put_chunk(r.dz, c, odd);
        load_field_pair(ray, offsetof(Ray, tnear), even, odd);
        put_chunk(r.tnear, c, even), put_chunk(r.tfar, c, odd);
    }
    // 32-bit lanes: the stored layouts' ids (narrow_sphere_id(), core/ray.h).
    ignore = UInts<W>{} + kNoStoredSphere;
    for (int l = 0; l < n; ++l) ignore[l] = narrow_sphere_id(rays[l].ignore_sphere);
    return r;
}

/// to_float_ray() of every lane, in the scalar form's operation order. Untraceable lanes
/// (ray_is_traceable() false, or from n on) become zeros, as the scalar form leaves them.
template <int W>
inline FloatRayLanes<W> to_float_rays(const RayLanes<W>& r, const UInts<W>& ignore, int n,
                                      SceneBall scene) {
    static_assert(W == 2 * kDoubleWidth, "a group is two registers of doubles");
    FloatRayLanes<W> out;
    out.n = n;
    out.ignore = ignore;
    out.traceable = 0;
    const Doubles zero = splat_double(0.0), inf = splat_double(INFINITY);
    const double outside = scene.radius + kRebaseMargin;
    const Doubles outside_sq = splat_double(outside * outside);
    // Each field's two halves, joined into its register at the end: stored half by half
    // into the lanes, each register read back whole stalled on store forwarding
    // (docs/experiments.md, 2026-12-22, session 23).
    HalfFloats ox[2], oy[2], oz[2], dx[2], dy[2], dz[2], tnear_f[2], tfar_f[2];
    for (int c = 0; c < 2; ++c) {
        const DoubleVec3 o{chunk<Doubles>(r.ox, c), chunk<Doubles>(r.oy, c),
                           chunk<Doubles>(r.oz, c)};
        const DoubleVec3 d{chunk<Doubles>(r.dx, c), chunk<Doubles>(r.dy, c),
                           chunk<Doubles>(r.dz, c)};
        const Doubles tnear = chunk<Doubles>(r.tnear, c), tfar = chunk<Doubles>(r.tfar, c);
        // ray_is_traceable(): finite, non-zero direction, no NaN end, tnear <= tfar.
        const auto finite = [&](const DoubleVec3& v) {
            return (abs_doubles(v.x) < inf) & (abs_doubles(v.y) < inf) &
                   (abs_doubles(v.z) < inf);
        };
        const Longs traced = finite(o) & finite(d) &
                             ((d.x != zero) | (d.y != zero) | (d.z != zero)) &
                             (tnear == tnear) & (tfar == tfar) & (tnear <= tfar);
        const Longs live = traced & (lane_numbers(c) < n);
        out.traceable |= double_mask_bits(live) << (c * kDoubleWidth);
        const Doubles along = -dot(o, d);
        const DoubleVec3 closest{o.x + d.x * along, o.y + d.y * along, o.z + d.z * along};
        const Doubles disc = outside_sq - dot(closest, closest);
        const Longs rebase = live & (dot(o, o) > outside_sq) & (along > zero) & (disc > zero);
        // The square root only where some lane is rebased, as the scalar form takes it: rays
        // that start inside the ball (every shadow and reflection ray off a sphere) need
        // none, and its latency held up the whole conversion (docs/experiments.md,
        // 2026-12-22, session 22). std::max(0.0, entry) is (0.0 < entry) ? entry : 0.0.
        Doubles shift = zero;
        if (double_mask_bits(rebase)) {
            const Doubles entry = along - sqrt_doubles(disc);
            shift = rebase ? ((zero < entry) ? entry : zero) : zero;
        }
        put_chunk(out.t_base, c, shift);
        const auto to_float = [&](Doubles v) {
            return __builtin_convertvector(live ? v : zero, HalfFloats);
        };
        ox[c] = to_float(o.x + d.x * shift), oy[c] = to_float(o.y + d.y * shift);
        oz[c] = to_float(o.z + d.z * shift);
        dx[c] = to_float(d.x), dy[c] = to_float(d.y), dz[c] = to_float(d.z);
        tnear_f[c] = to_float(tnear - shift), tfar_f[c] = to_float(tfar - shift);
    }
    out.ox = join_halves(ox[0], ox[1]);
    out.oy = join_halves(oy[0], oy[1]);
    out.oz = join_halves(oz[0], oz[1]);
    out.dx = join_halves(dx[0], dx[1]);
    out.dy = join_halves(dy[0], dy[1]);
    out.dz = join_halves(dz[0], dz[1]);
    out.tnear = join_halves(tnear_f[0], tnear_f[1]);
    out.tfar = join_halves(tfar_f[0], tfar_f[1]);
    return out;
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
