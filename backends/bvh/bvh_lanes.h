#pragma once
// Float lanes for the wide BVH's box tests, as GCC vector extensions: IEEE lane by lane, so
// the bits are the scalar code's. Kept to this one header so that the shared SIMD layer
// (lanes of 4/8/16 with run-time ISA dispatch) can replace it without touching the walk:
// the walk needs a float and an int vector of N lanes, splat, a NaN-dropping min/max,
// loads, and a lane mask as bits.

#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Eight-lane vectors passed by value in an SSE2 build: GCC warns that the ABI would differ
// under AVX. These helpers are inline and never cross a translation unit.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace sphereflake::bvh {

template <int N>
struct Lanes {
    // typedef, not using: GCC drops a dependent vector_size on an alias declaration.
    typedef float Floats __attribute__((vector_size(N * sizeof(float))));
    typedef std::int32_t Mask __attribute__((vector_size(N * sizeof(std::int32_t))));
    static_assert(sizeof(Floats) == N * sizeof(float));

    static Floats splat(float v) { return Floats{} + v; }
    static Floats load(const float* p) {
        Floats v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    /// a > b ? a : b lane by lane; a NaN in `a` keeps `b` (SSE's maxps does the same), so
    /// a slab that gives 0 * inf leaves the interval as it was.
    static Floats max(Floats a, Floats b) { return a > b ? a : b; }
    /// a < b ? a : b lane by lane; a NaN in `a` keeps `b`.
    static Floats min(Floats a, Floats b) { return a < b ? a : b; }

    /// Bit l set where lane l of `m` is true.
    static unsigned bits(Mask m) {
#if defined(__SSE2__)
        unsigned out = 0;
        for (int h = 0; h < N / 4; ++h) {
            __m128i part;
            std::memcpy(&part, reinterpret_cast<const char*>(&m) + 16 * h, 16);
            out |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(part))) << (4 * h);
        }
        return out;
#else
        unsigned out = 0;
        for (int l = 0; l < N; ++l) out |= (m[l] != 0 ? 1u : 0u) << l;
        return out;
#endif
    }
};

}  // namespace sphereflake::bvh
