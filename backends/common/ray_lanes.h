#pragma once
// core/float_ray.h's to_float_ray() for W rays at once: the double rays of a batch loaded into
// lanes and turned into float lanes with its exact operations (the way back, to_double_hit(),
// is found_lanes.h). Same bits as the scalar form (plain IEEE lane arithmetic, no
// contraction); what changes is that W rays share each instruction. Measured
// (docs/experiments.md): done one ray at a time, the two conversions took more of a level-6
// primary trace than the packet walk itself. Per-ISA code (see simd_lanes.h).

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

/// Lane l of register `c` is ray min(c * kDoubleWidth + l, n - 1): never a read past the
/// batch, and lanes from n on are masked off afterwards.
inline Longs ray_indices(int c, int n) {
    Longs index;
    for (int l = 0; l < kDoubleWidth; ++l) index[l] = c * kDoubleWidth + l;
    // One vector minimum: std::min lane by lane compiled to a compare-and-branch per lane.
    const Longs last = Longs{} + (n - 1);
    return index < last ? index : last;
}

/// The double at byte `offset` of each indexed ray, one register of them: a gather where the
/// variant has one (building the register from scalar stores instead stalls on the store
/// forwarding of every lane, measured as 14% of a level-6 primary trace).
inline Doubles gather_field(const Ray* rays, Longs index, std::size_t offset) {
    const auto* base = reinterpret_cast<const char*>(rays) + offset;
    const Longs bytes = index * static_cast<std::int64_t>(sizeof(Ray));
#if defined(__AVX512F__)
    // The masked form, for the reason sqrt_doubles() gives.
    return reinterpret_cast<Doubles>(
        _mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xff, __m512i(bytes), base, 1));
#elif defined(__AVX2__)
    return reinterpret_cast<Doubles>(
        _mm256_i64gather_pd(reinterpret_cast<const double*>(base), __m256i(bytes), 1));
#else
    Doubles v;
    for (int l = 0; l < kDoubleWidth; ++l) std::memcpy(&v[l], base + bytes[l], sizeof(double));
    return v;
#endif
}

template <int W>
inline RayLanes<W> load_rays(const Ray* rays, int n, UInts<W>& ignore) {
    static_assert(std::is_standard_layout_v<Ray>);
    RayLanes<W> r;
    for (int c = 0; c < W / kDoubleWidth; ++c) {
        const Longs index = ray_indices(c, n);
        put_chunk(r.ox, c, gather_field(rays, index, offsetof(Ray, origin.x)));
        put_chunk(r.oy, c, gather_field(rays, index, offsetof(Ray, origin.y)));
        put_chunk(r.oz, c, gather_field(rays, index, offsetof(Ray, origin.z)));
        put_chunk(r.dx, c, gather_field(rays, index, offsetof(Ray, direction.x)));
        put_chunk(r.dy, c, gather_field(rays, index, offsetof(Ray, direction.y)));
        put_chunk(r.dz, c, gather_field(rays, index, offsetof(Ray, direction.z)));
        put_chunk(r.tnear, c, gather_field(rays, index, offsetof(Ray, tnear)));
        put_chunk(r.tfar, c, gather_field(rays, index, offsetof(Ray, tfar)));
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
    FloatRayLanes<W> out;
    out.n = n;
    out.ignore = ignore;
    out.traceable = 0;
    const Doubles zero = splat_double(0.0), inf = splat_double(INFINITY);
    const double outside = scene.radius + kRebaseMargin;
    const Doubles outside_sq = splat_double(outside * outside);
    for (int c = 0; c < W / kDoubleWidth; ++c) {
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
        const Longs live = traced & (ray_indices(c, W) < n);
        out.traceable |= double_mask_bits(live) << (c * kDoubleWidth);
        const Doubles along = -dot(o, d);
        const DoubleVec3 closest{o.x + d.x * along, o.y + d.y * along, o.z + d.z * along};
        const Doubles disc = outside_sq - dot(closest, closest);
        const Doubles entry = along - sqrt_doubles(disc);
        const Longs rebase = live & (dot(o, o) > outside_sq) & (along > zero) & (disc > zero);
        // std::max(0.0, entry) is (0.0 < entry) ? entry : 0.0.
        const Doubles shift = rebase ? ((zero < entry) ? entry : zero) : zero;
        put_chunk(out.t_base, c, shift);
        const auto to_float = [&](Doubles v) {
            return __builtin_convertvector(live ? v : zero, HalfFloats);
        };
        float* f = nullptr;
        f = reinterpret_cast<float*>(&out.ox), put_chunk(f, c, to_float(o.x + d.x * shift));
        f = reinterpret_cast<float*>(&out.oy), put_chunk(f, c, to_float(o.y + d.y * shift));
        f = reinterpret_cast<float*>(&out.oz), put_chunk(f, c, to_float(o.z + d.z * shift));
        f = reinterpret_cast<float*>(&out.dx), put_chunk(f, c, to_float(d.x));
        f = reinterpret_cast<float*>(&out.dy), put_chunk(f, c, to_float(d.y));
        f = reinterpret_cast<float*>(&out.dz), put_chunk(f, c, to_float(d.z));
        f = reinterpret_cast<float*>(&out.tnear), put_chunk(f, c, to_float(tnear - shift));
        f = reinterpret_cast<float*>(&out.tfar), put_chunk(f, c, to_float(tfar - shift));
    }
    return out;
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
