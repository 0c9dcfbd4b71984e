#pragma once
// core/float_ray.h for W rays at once: the double rays of a batch loaded into lanes, turned
// into float lanes with to_float_ray()'s exact operations, and the float hits turned back
// into double hits with to_double_hit()'s, lane by lane. Same bits as the scalar forms (plain
// IEEE lane arithmetic, no contraction); what changes is that W rays share each instruction.
// Measured in docs/layouts.md: done one ray at a time, the two conversions took more of a
// level-6 primary trace than the packet walk itself. Per-ISA code (see simd_lanes.h).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <glm/vec3.hpp>

#include "backends/common/simd_lanes.h"
#include "core/float_ray.h"
#include "core/ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Doubles in one register of the variant: 8 with AVX-512, 4 with AVX2, 2 with SSE2. The
/// double arithmetic runs a register at a time: GCC splits wider generic vectors, but lowers
/// some of their operations (selects) lane by lane, which measured slower than scalar code.
#if defined(__AVX512F__)
inline constexpr int kDoubleWidth = 8;
#elif defined(__AVX__)
inline constexpr int kDoubleWidth = 4;
#else
inline constexpr int kDoubleWidth = 2;
#endif

typedef double Doubles __attribute__((vector_size(kDoubleWidth * sizeof(double))));
typedef std::int64_t Longs __attribute__((vector_size(kDoubleWidth * sizeof(std::int64_t))));
typedef float HalfFloats __attribute__((vector_size(kDoubleWidth * sizeof(float))));

inline Doubles splat_double(double v) {
    return Doubles{} + v;
}

/// Square roots lane by lane (each correctly rounded: the same bits as std::sqrt).
inline Doubles sqrt_lanes(Doubles v) {
#if defined(__AVX512F__)
    // The masked form: the plain one reads an undefined vector GCC 12 warns about.
    return reinterpret_cast<Doubles>(_mm512_maskz_sqrt_pd(0xff, __m512d(v)));
#elif defined(__AVX__)
    return reinterpret_cast<Doubles>(_mm256_sqrt_pd(__m256d(v)));
#else
    return reinterpret_cast<Doubles>(_mm_sqrt_pd(__m128d(v)));
#endif
}

/// |v| lane by lane.
inline Doubles abs_lanes(Doubles v) {
    return reinterpret_cast<Doubles>(reinterpret_cast<Longs>(v) & INT64_MAX);
}

/// std::copysign lane by lane.
inline Doubles copysign_lanes(Doubles magnitude, Doubles sign) {
    return reinterpret_cast<Doubles>((reinterpret_cast<Longs>(magnitude) & INT64_MAX) |
                                     (reinterpret_cast<Longs>(sign) & INT64_MIN));
}

/// Lane l of a comparison's result as bit l.
inline unsigned mask_bits(Longs m) {
#if defined(__AVX512DQ__)
    return _mm512_movepi64_mask(__m512i(m));
#elif defined(__AVX__)
    return unsigned(_mm256_movemask_pd(__m256d(m)));
#else
    return unsigned(_mm_movemask_pd(__m128d(m)));
#endif
}

/// Three double lanes: a vector per coordinate.
struct DoubleVec3 {
    Doubles x, y, z;
};

/// (x*x' + y*y') + z*z', exact_math.h's dot() lane by lane.
inline Doubles dot(const DoubleVec3& a, const DoubleVec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// Register `c` of a W-lane array.
template <typename V, typename T>
inline V chunk(const T* lanes, int c) {
    V v;
    std::memcpy(&v, lanes + c * kDoubleWidth, sizeof v);
    return v;
}
template <typename T, typename V>
inline void put_chunk(T* lanes, int c, V v) {
    std::memcpy(lanes + c * kDoubleWidth, &v, sizeof v);
}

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
    // The masked form, for the reason sqrt_lanes() gives.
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
            return (abs_lanes(v.x) < inf) & (abs_lanes(v.y) < inf) & (abs_lanes(v.z) < inf);
        };
        const Longs traced = finite(o) & finite(d) &
                             ((d.x != zero) | (d.y != zero) | (d.z != zero)) &
                             (tnear == tnear) & (tfar == tfar) & (tnear <= tfar);
        const Longs live = traced & (ray_indices(c, W) < n);
        out.traceable |= mask_bits(live) << (c * kDoubleWidth);
        const Doubles along = -dot(o, d);
        const DoubleVec3 closest{o.x + d.x * along, o.y + d.y * along, o.z + d.z * along};
        const Doubles disc = outside_sq - dot(closest, closest);
        const Doubles entry = along - sqrt_lanes(disc);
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

/// What a walk found for each lane of a group: the float t, the sphere and its centre and
/// radius as stored, and 1.0 / double(radius) (the same for every sphere of a depth, so a
/// layout keeps it per depth instead of dividing per hit). `Id` is the layout's own id: the
/// stored layouts' 32 bits, or SphereId. id kNone (kNoStoredSphere, or kNoSphere): a miss.
template <int W, typename Id = StoredSphereId>
struct FoundLanes {
    static constexpr Id kNone = std::numeric_limits<Id>::max();
    float t[W] = {};
    Id id[W];
    float cx[W] = {}, cy[W] = {}, cz[W] = {}, radius[W] = {};
    double inverse_radius[W] = {};

    FoundLanes() {
        for (auto& i : id) i = kNone;
    }

    /// Lane l's sphere: its centre as stored, and `depth`'s radius and 1 / radius (any
    /// layout's per-depth row with those two members).
    template <typename Depth>
    void set_sphere(int l, const glm::vec3& centre, const Depth& depth) {
        cx[l] = centre.x, cy[l] = centre.y, cz[l] = centre.z;
        radius[l] = depth.radius;
        inverse_radius[l] = depth.inverse_radius;
    }
};

/// to_double_hit() of every lane with a hit, written to hits[0, n) with the id widened to
/// SphereId; misses get Hit{}.
template <int W, typename Id>
inline void write_double_hits(const RayLanes<W>& r, const FloatRayLanes<W>& f,
                              const FoundLanes<W, Id>& found, Hit* hits) {
    for (int c = 0; c * kDoubleWidth < f.n; ++c) {
        const int end = std::min(f.n, (c + 1) * kDoubleWidth);
        bool any = false;
        for (int l = c * kDoubleWidth; l < end; ++l) any |= found.id[l] != found.kNone;
        if (!any) {
            // Every lane missed: no square root and division for them (the sky around the
            // flake is whole registers of misses).
            for (int l = c * kDoubleWidth; l < end; ++l) hits[l] = Hit{};
            continue;
        }
        const auto widen = [&](const float* lanes) {
            return __builtin_convertvector(chunk<HalfFloats>(lanes, c), Doubles);
        };
        const DoubleVec3 o{chunk<Doubles>(r.ox, c), chunk<Doubles>(r.oy, c),
                           chunk<Doubles>(r.oz, c)};
        const DoubleVec3 d{chunk<Doubles>(r.dx, c), chunk<Doubles>(r.dy, c),
                           chunk<Doubles>(r.dz, c)};
        const DoubleVec3 centre{widen(found.cx), widen(found.cy), widen(found.cz)};
        const Doubles radius = widen(found.radius);
        const Doubles estimate = chunk<Doubles>(f.t_base, c) + widen(found.t);

        const DoubleVec3 off{o.x - centre.x, o.y - centre.y, o.z - centre.z};
        const Doubles b = -dot(off, d);
        const DoubleVec3 closest{off.x + d.x * b, off.y + d.y * b, off.z + d.z * b};
        const Doubles r_sq = radius * radius;
        const Doubles disc = r_sq - dot(closest, closest);
        const Doubles q = b + copysign_lanes(sqrt_lanes(disc), b);
        const Doubles other = (dot(off, off) - r_sq) / q;
        Doubles refined = abs_lanes(q - estimate) < abs_lanes(other - estimate) ? q : other;
        refined = (refined > chunk<Doubles>(r.tnear, c)) & (refined < chunk<Doubles>(r.tfar, c))
                      ? refined
                      : estimate;
        refined = disc >= splat_double(0.0) ? refined : estimate;

        const Doubles inverse = chunk<Doubles>(found.inverse_radius, c);
        const DoubleVec3 normal{(o.x + d.x * refined - centre.x) * inverse,
                                (o.y + d.y * refined - centre.y) * inverse,
                                (o.z + d.z * refined - centre.z) * inverse};
        for (int i = 0; i < kDoubleWidth; ++i) {
            const int l = c * kDoubleWidth + i;
            if (l >= f.n) break;
            if (found.id[l] == found.kNone) {
                hits[l] = Hit{};
                continue;
            }
            hits[l] =
                Hit{refined[i], {normal.x[i], normal.y[i], normal.z[i]}, SphereId{found.id[l]}};
        }
    }
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
