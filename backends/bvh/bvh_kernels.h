#pragma once
// The entry points of the bvh walks, one set per layout and ISA (bvh2_walk.cpp and
// bvh_wide_walk.cpp are compiled once per ISA by sphereflake_isa_variants), and the run-time
// choice between them. Plain declarations: no ISA-specific code crosses this header.

#include <cstdint>
#include <span>

#include "backends/bvh/bvh_nodes.h"
#include "backends/common/isa.h"
#include "core/backend.h"
#include "core/ray.h"

namespace sphereflake::bvh {

/// One layout's walks for one ISA; each call handles a whole batch of rays.
template <typename Tree>
struct BvhKernels {
    void (*intersect)(const Tree&, std::span<const Ray>, std::span<Hit>);
    void (*occluded)(const Tree&, std::span<const Ray>, std::span<std::uint8_t>);
    void (*count)(const Tree&, std::span<const Ray>, bool any_hit, TraversalCounts&);
};

/// The walks of `Tree`'s layout compiled for `isa` (bvh_dispatch.cpp).
template <typename Tree>
BvhKernels<Tree> bvh_kernels(Isa isa);
template <>
BvhKernels<Bvh2Tree> bvh_kernels(Isa isa);
template <>
BvhKernels<WideTree<4>> bvh_kernels(Isa isa);
template <>
BvhKernels<WideTree<8>> bvh_kernels(Isa isa);

// Per ISA: <SPHEREFLAKE_KERNELS>_<layout>, e.g. bvh_kernels_avx2_bvh8.
BvhKernels<Bvh2Tree> bvh_kernels_sse2_bvh2();
BvhKernels<Bvh2Tree> bvh_kernels_avx2_bvh2();
BvhKernels<Bvh2Tree> bvh_kernels_avx512_bvh2();
BvhKernels<WideTree<4>> bvh_kernels_sse2_bvh4();
BvhKernels<WideTree<4>> bvh_kernels_avx2_bvh4();
BvhKernels<WideTree<4>> bvh_kernels_avx512_bvh4();
BvhKernels<WideTree<8>> bvh_kernels_sse2_bvh8();
BvhKernels<WideTree<8>> bvh_kernels_avx2_bvh8();
BvhKernels<WideTree<8>> bvh_kernels_avx512_bvh8();

}  // namespace sphereflake::bvh
