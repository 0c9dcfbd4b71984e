#pragma once
// Float lanes of width 4, 8 or 16 as GCC/Clang vector extensions, for the walks compiled once
// per ISA (isa_variants.cmake). Plain operators give IEEE results lane by lane, the same bits
// as scalar code; only square root and mask extraction need intrinsics.
//
// Include only from a translation unit compiled per ISA: everything here lives in the
// namespace SPHEREFLAKE_ISA_NS names, so the AVX-512 copy of an inline function can never
// stand in for the SSE2 one at link time.

#include <cstdint>
#include <cstring>

#include <immintrin.h>

#ifndef SPHEREFLAKE_ISA_NS
#error "compile per ISA: SPHEREFLAKE_ISA_NS names the variant (isa_variants.cmake)"
#endif

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// The widest lane count the variant being compiled has in one register.
#if defined(__AVX512F__)
inline constexpr int kWidth = 16;
#elif defined(__AVX2__)
inline constexpr int kWidth = 8;
#else
inline constexpr int kWidth = 4;
#endif

// An alias template would drop the vector attribute (GCC), so the types hang off a struct.
template <int W>
struct LaneTypes {
    typedef float Floats __attribute__((vector_size(W * sizeof(float))));
    typedef std::int32_t Ints __attribute__((vector_size(W * sizeof(std::int32_t))));
    typedef std::uint32_t UInts __attribute__((vector_size(W * sizeof(std::uint32_t))));
};
template <int W>
using Floats = typename LaneTypes<W>::Floats;
template <int W>
using Ints = typename LaneTypes<W>::Ints;
template <int W>
using UInts = typename LaneTypes<W>::UInts;

/// v in every lane, as it is (one broadcast): `Floats<W>{} + v` would add +0.0 first, an
/// instruction on every splat that turns -0.0 into +0.0.
template <int W>
inline Floats<W> splat(float v) {
    return __builtin_shuffle(Floats<W>{v}, Ints<W>{});  // lane 0 everywhere
}

/// W floats from `p`, unaligned.
template <int W>
inline Floats<W> load(const float* p) {
    Floats<W> v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

/// The first `count` floats from `p` (1 or W, or 9 with 16 lanes), zeros after, reading
/// nothing past p + count: the last family of an array ends the allocation.
template <int W>
inline Floats<W> load_first(const float* p, int count) {
#if defined(__AVX512F__)
    if constexpr (W == 16)
        if (count < W)
            return reinterpret_cast<Floats<W>>(_mm512_maskz_loadu_ps((1u << count) - 1, p));
#endif
    if (count == W) return load<W>(p);
    Floats<W> v{};
    for (int l = 0; l < count; ++l) v[l] = p[l];
    return v;
}

/// base[index[l]] for every lane: a gather where the variant has one.
template <int W>
inline Floats<W> gather(const float* base, Ints<W> index) {
#if defined(__AVX512F__)
    // The masked form: the plain one reads an undefined vector GCC 12 warns about.
    if constexpr (W == 16)
        return reinterpret_cast<Floats<W>>(
            _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xffff, __m512i(index), base, 4));
#endif
#if defined(__AVX2__)
    if constexpr (W == 8)
        return reinterpret_cast<Floats<W>>(
            _mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, __m256i(index),
                                     _mm256_castsi256_ps(_mm256_set1_epi32(-1)), 4));
#endif
    Floats<W> v;
    for (int l = 0; l < W; ++l) v[l] = base[index[l]];
    return v;
}

/// W floats to `p`, unaligned.
template <int W>
inline void store(float* p, Floats<W> v) {
    std::memcpy(p, &v, sizeof v);
}

/// a > b ? a : b lane by lane (maxps): where `a` is NaN the lane keeps `b`, so a slab that
/// gives 0 * inf leaves an interval as it was.
template <int W>
inline Floats<W> max_lanes(Floats<W> a, Floats<W> b) {
    return a > b ? a : b;
}

/// a < b ? a : b lane by lane (minps): where `a` is NaN the lane keeps `b`.
template <int W>
inline Floats<W> min_lanes(Floats<W> a, Floats<W> b) {
    return a < b ? a : b;
}

/// The largest lane of v (none NaN), by halving: the same value as a max taken lane by lane,
/// in log2(W) steps instead of W.
template <int W>
inline float largest_lane(Floats<W> v) {
    if constexpr (W >= 16)
        v = max_lanes<W>(v, __builtin_shuffle(v, Ints<W>{8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2,
                                                         3, 4, 5, 6, 7}));
    if constexpr (W >= 8) {
        Ints<W> half{};
        for (int l = 0; l < W; ++l) half[l] = (l & ~7) | ((l + 4) & 7);
        v = max_lanes<W>(v, __builtin_shuffle(v, half));
    }
    Ints<W> quarter{}, eighth{};
    for (int l = 0; l < W; ++l) quarter[l] = l ^ 2, eighth[l] = l ^ 1;
    v = max_lanes<W>(v, __builtin_shuffle(v, quarter));
    v = max_lanes<W>(v, __builtin_shuffle(v, eighth));
    return v[0];
}

template <int W>
inline Floats<W> sqrt_lanes(Floats<W> v) {
#if defined(__AVX512F__)
    if constexpr (W == 16)
        return reinterpret_cast<Floats<W>>(_mm512_maskz_sqrt_ps(0xffff, __m512(v)));
#endif
#if defined(__AVX__)
    if constexpr (W == 8) return reinterpret_cast<Floats<W>>(_mm256_sqrt_ps(__m256(v)));
#endif
    if constexpr (W == 4) {
        return reinterpret_cast<Floats<W>>(_mm_sqrt_ps(__m128(v)));
    } else {
        Floats<W> out;  // widths the variant has no register for
        for (int l = 0; l < W; ++l) out[l] = __builtin_sqrtf(v[l]);
        return out;
    }
}

/// std::copysign lane by lane: the magnitude of `magnitude`, the sign of `sign`.
template <int W>
inline Floats<W> copysign_lanes(Floats<W> magnitude, Floats<W> sign) {
    const Ints<W> m = reinterpret_cast<Ints<W>>(magnitude) & 0x7fffffff;
    const Ints<W> s = reinterpret_cast<Ints<W>>(sign) & static_cast<std::int32_t>(0x80000000u);
    return reinterpret_cast<Floats<W>>(m | s);
}

/// Bit l set where lane l of `m` is true (all ones).
template <int W>
inline unsigned mask_bits(Ints<W> m) {
#if defined(__AVX512DQ__)
    if constexpr (W == 16) return _mm512_movepi32_mask(__m512i(m));
#endif
#if defined(__AVX__)
    if constexpr (W == 8) return unsigned(_mm256_movemask_ps(__m256(m)));
#endif
    if constexpr (W == 4) {
        return unsigned(_mm_movemask_ps(__m128(m)));
    } else {
        unsigned bits = 0;
        for (int l = 0; l < W; ++l) bits |= (m[l] != 0 ? 1u : 0u) << l;
        return bits;
    }
}

/// A lane comparison straight to bits: with AVX-512 a compare into a mask register, without
/// the round trip through a vector of all-ones lanes that the vector extensions take. NaN
/// lanes compare false, as the C++ operators do.
enum class Cmp { kLt, kLe, kGt, kGe };

template <Cmp C, int W>
inline unsigned cmp_bits(Floats<W> a, Floats<W> b) {
#if defined(__AVX512F__)
    if constexpr (W == 16) {
        constexpr int predicate = C == Cmp::kLt   ? _CMP_LT_OQ
                                  : C == Cmp::kLe ? _CMP_LE_OQ
                                  : C == Cmp::kGt ? _CMP_GT_OQ
                                                  : _CMP_GE_OQ;
        return _mm512_cmp_ps_mask(__m512(a), __m512(b), predicate);
    }
#endif
    if constexpr (C == Cmp::kLt) return mask_bits<W>(a < b);
    if constexpr (C == Cmp::kLe) return mask_bits<W>(a <= b);
    if constexpr (C == Cmp::kGt) return mask_bits<W>(a > b);
    return mask_bits<W>(a >= b);
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
