#pragma once
// Double lanes of one register (8 with AVX-512, 4 with AVX2, 2 with SSE2) and the few
// operations on them the ray conversions (ray_lanes.h, found_lanes.h) and the placement of
// families (family_lanes.h) need. Named for doubles, apart from simd_lanes.h's float lanes.
// Per-ISA code (see simd_lanes.h).

#include <cstdint>
#include <cstring>

#include "backends/common/simd_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Doubles in one register of the variant: 8 with AVX-512, 4 with AVX2, 2 with SSE2. The
/// double arithmetic runs a register at a time: GCC splits wider generic vectors, but lowers
/// some of their operations (selects) lane by lane, which measured slower than scalar code.
inline constexpr int kDoubleWidth = kWidth / 2;  // a register of floats holds kWidth

typedef double Doubles __attribute__((vector_size(kDoubleWidth * sizeof(double))));
typedef std::int64_t Longs __attribute__((vector_size(kDoubleWidth * sizeof(std::int64_t))));
typedef float HalfFloats __attribute__((vector_size(kDoubleWidth * sizeof(float))));

/// Two halves of rounded doubles as one float register, without a trip through memory (a
/// store of halves then a load of the whole stalls on store forwarding).
inline Floats<kWidth> join_halves(HalfFloats lo, HalfFloats hi) {
#if defined(__AVX512F__)
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14,
                                   15);
#elif defined(__AVX__)
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3);
#endif
}

/// v in every lane, as it is (see splat() in simd_lanes.h).
inline Doubles splat_double(double v) {
    return __builtin_shuffle(Doubles{v}, Longs{});  // lane 0 everywhere
}

/// Square roots lane by lane (each correctly rounded: the same bits as std::sqrt).
inline Doubles sqrt_doubles(Doubles v) {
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
inline Doubles abs_doubles(Doubles v) {
    return reinterpret_cast<Doubles>(reinterpret_cast<Longs>(v) & INT64_MAX);
}

/// std::copysign lane by lane.
inline Doubles copysign_doubles(Doubles magnitude, Doubles sign) {
    return reinterpret_cast<Doubles>((reinterpret_cast<Longs>(magnitude) & INT64_MAX) |
                                     (reinterpret_cast<Longs>(sign) & INT64_MIN));
}

/// Lane l of a comparison's result as bit l.
inline unsigned double_mask_bits(Longs m) {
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

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
