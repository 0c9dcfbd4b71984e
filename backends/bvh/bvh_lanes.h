#pragma once
// Float lanes for the wide BVH's box tests, as GCC vector extensions: IEEE lane by lane, so
// the bits are the scalar code's. Kept to this one header so that the shared SIMD layer
// (lanes of 4/8/16 with run-time ISA dispatch) can replace it without touching the walk:
// the walk needs a float vector of N lanes with - and *, splat, load, store, a
// NaN-dropping min/max, and a lane-wise a <= b as bits.

#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Vectors passed by value in an SSE2 build: GCC warns that the ABI would differ under AVX.
// These helpers are inline and never cross a translation unit.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace sphereflake::bvh {
namespace detail {

typedef float Quad __attribute__((vector_size(16)));

/// N lanes as N/4 SSE quads. GCC lowers vectors wider than the target's registers through
/// the stack lane by lane (measured: bvh8 at half bvh4's speed in an SSE2 build), so
/// without AVX eight lanes are two explicit quads.
template <int N>
struct Quads {
    Quad q[N / 4];
    friend Quads operator-(Quads a, const Quads& b) {
        for (int i = 0; i < N / 4; ++i) a.q[i] -= b.q[i];
        return a;
    }
    friend Quads operator*(Quads a, const Quads& b) {
        for (int i = 0; i < N / 4; ++i) a.q[i] *= b.q[i];
        return a;
    }
};

template <int N>
struct Native {
    // typedef, not using: GCC drops a dependent vector_size on an alias declaration.
    typedef float type __attribute__((vector_size(N * sizeof(float))));
};

}  // namespace detail

template <int N>
struct Lanes {
#if defined(__AVX__)
    static constexpr bool kByQuads = false;
#else
    static constexpr bool kByQuads = N > 4;
#endif
    using Floats =
        std::conditional_t<kByQuads, detail::Quads<N>, typename detail::Native<N>::type>;
    static_assert(sizeof(Floats) == N * sizeof(float));

    static Floats splat(float v) {
        Floats out;
        if constexpr (kByQuads) {
            for (auto& q : out.q) q = detail::Quad{} + v;
        } else {
            out = Floats{} + v;
        }
        return out;
    }
    static Floats load(const float* p) {
        Floats v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    static void store(float* p, const Floats& v) {
        std::memcpy(p, &v, sizeof v);
    }

    /// a > b ? a : b lane by lane; a NaN in `a` keeps `b` (SSE's maxps does the same), so
    /// a slab that gives 0 * inf leaves the interval as it was.
    static Floats max(const Floats& a, const Floats& b) {
        return zip(a, b, [](auto x, auto y) { return x > y ? x : y; });
    }
    /// a < b ? a : b lane by lane; a NaN in `a` keeps `b`.
    static Floats min(const Floats& a, const Floats& b) {
        return zip(a, b, [](auto x, auto y) { return x < y ? x : y; });
    }

    /// Bit l set where lane l of a <= lane l of b (false for NaN).
    static unsigned bits_le(const Floats& a, const Floats& b) {
#if defined(__AVX__)
        if constexpr (N == 8) {
            __m256 x, y;
            std::memcpy(&x, &a, 32);
            std::memcpy(&y, &b, 32);
            return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(x, y, _CMP_LE_OQ)));
        }
#endif
#if defined(__SSE2__)
        if constexpr (N % 4 == 0) {
            unsigned out = 0;
            for (int i = 0; i < N / 4; ++i) {
                __m128 x, y;
                std::memcpy(&x, reinterpret_cast<const char*>(&a) + 16 * i, 16);
                std::memcpy(&y, reinterpret_cast<const char*>(&b) + 16 * i, 16);
                out |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(x, y))) << (4 * i);
            }
            return out;
        }
#endif
        float x[N], y[N];
        store(x, a);
        store(y, b);
        unsigned out = 0;
        for (int l = 0; l < N; ++l) out |= (x[l] <= y[l] ? 1u : 0u) << l;
        return out;
    }

  private:
    template <typename Op>
    static Floats zip(const Floats& a, const Floats& b, Op op) {
        if constexpr (kByQuads) {
            Floats out;
            for (int i = 0; i < N / 4; ++i) out.q[i] = op(a.q[i], b.q[i]);
            return out;
        } else {
            return op(a, b);
        }
    }
};

}  // namespace sphereflake::bvh
