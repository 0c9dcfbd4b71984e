#pragma once
// Float lanes for the packet walk, as GCC/Clang vector extensions: plain operators, IEEE
// results lane by lane (the same bits as the scalar code). Eight lanes where the target has
// AVX (SPHEREFLAKE_NATIVE on a machine with it), four (one SSE register) otherwise: eight
// lanes split over SSE registers measured slower than one ray at a time.

#include <cstdint>

namespace sphereflake {

#if defined(__AVX__)
inline constexpr int kLanes = 8;
#else
inline constexpr int kLanes = 4;
#endif

using Floats = float __attribute__((vector_size(kLanes * sizeof(float))));
using Mask = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

inline Floats splat(float v) {
    return Floats{} + v;
}

/// Bit l set where lane l of `m` is true.
inline unsigned mask_bits(Mask m) {
    unsigned bits = 0;
    for (int l = 0; l < kLanes; ++l) bits |= (m[l] != 0 ? 1u : 0u) << l;
    return bits;
}

inline bool any(Mask m) {
    return mask_bits(m) != 0;
}

}  // namespace sphereflake
