#pragma once
// Four doubles in one value, for the renderer's per-ray arithmetic where four independent
// results share each operation: a point's lights, a row's corners. GCC's vector extension,
// so that the one source runs as two SSE2 halves in the default build and as one AVX
// register under -march=native. Every operation is IEEE's on each lane, with contraction off
// (sphereflake::flags), so each lane has the bits the scalar expression gives.

#include <emmintrin.h>
#ifdef __AVX__
#include <immintrin.h>
#endif

namespace sphereflake {

using FourDoubles = double __attribute__((vector_size(32)));

/// Each lane replaced by its square root (correctly rounded, as std::sqrt). In place, not
/// returned: without AVX, GCC warns (-Wpsabi) at every call that returns a 32-byte vector.
[[gnu::always_inline]] inline void take_sqrt(FourDoubles& v) {
#ifdef __AVX__
    v = FourDoubles(_mm256_sqrt_pd(__m256d(v)));
#else
    const __m128d lo = _mm_sqrt_pd(_mm_set_pd(v[1], v[0]));
    const __m128d hi = _mm_sqrt_pd(_mm_set_pd(v[3], v[2]));
    v = FourDoubles{lo[0], lo[1], hi[0], hi[1]};
#endif
}

/// Four vectors (a coordinate to a value, a vector to a lane) made unit length in place, each
/// as core/exact_math.h's normalize() makes one: v * (1 / sqrt(v . v)). `length` takes each
/// one's sqrt(v . v).
[[gnu::always_inline]] inline void normalize_lanes(FourDoubles& x, FourDoubles& y,
                                                   FourDoubles& z, FourDoubles& length) {
    length = x * x + y * y + z * z;
    take_sqrt(length);
    const FourDoubles inverse = 1.0 / length;
    x *= inverse, y *= inverse, z *= inverse;
}

}  // namespace sphereflake
