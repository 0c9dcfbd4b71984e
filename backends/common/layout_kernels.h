#pragma once
// The one shape of a SIMD layout's kernel table: its batch queries compiled for one ISA, as
// plain function pointers over the layout's scene (the data its walks read), and the build
// entry where a layout builds in that ISA's lanes. Each variant's SPHEREFLAKE_KERNELS()
// returns one (isa_variants.cmake); LayoutBackend (layout_backend.h) picks one at run time
// and calls it once per batch. Plain declarations: no ISA-specific code crosses this header,
// which the per-ISA walks and the host code both include.

#include <cstdint>
#include <span>

#include "core/backend.h"
#include "core/flake.h"
#include "core/ray.h"

namespace sphereflake {

/// One layout's kernels for one ISA. `SceneT`: what the walks read; `NodeT`: what `build`
/// writes (void where the layout builds on the host side and `build` stays null).
template <typename SceneT, typename NodeT = void>
struct LayoutKernels {
    using Scene = SceneT;
    using Node = NodeT;
    void (*intersect)(const Scene&, std::span<const Ray>, std::span<Hit>);
    void (*occluded)(const Scene&, std::span<const Ray>, std::span<std::uint8_t>);
    void (*count)(const Scene&, std::span<const Ray>, bool any_hit, TraversalCounts&);
    /// Writes the layout's nodes for a flake in this ISA's lanes (the family generator,
    /// backends/common/family_generator.h); null for a host-side build.
    void (*build)(const FlakeLayout&, Node*) = nullptr;
};

/// A layout's kernel tables, one entry point per ISA variant, for pick_variant().
template <typename Kernels>
struct KernelVariants {
    Kernels (*sse2)();
    Kernels (*avx2)();
    Kernels (*avx512)();
};

}  // namespace sphereflake

/// Declares the per-ISA entry points `prefix`_sse2, _avx2 and _avx512 that
/// sphereflake_layout(... KERNELS prefix ...) names SPHEREFLAKE_KERNELS in each variant, and
/// `prefix` itself: the three as the KernelVariants a LayoutBackend takes.
#define SPHEREFLAKE_LAYOUT_VARIANTS(Kernels, prefix)                 \
    Kernels prefix##_sse2();                                         \
    Kernels prefix##_avx2();                                         \
    Kernels prefix##_avx512();                                       \
    inline constexpr ::sphereflake::KernelVariants<Kernels> prefix { \
        &prefix##_sse2, &prefix##_avx2, &prefix##_avx512             \
    }
