#pragma once
// The kernel tables of the bvh walks, one per layout and ISA (bvh2_walk.cpp and
// bvh_wide_walk.cpp are compiled once per ISA by sphereflake_layout), as the variants a
// LayoutBackend picks from. Plain declarations: no ISA-specific code crosses this header.

#include "backends/bvh/bvh_nodes.h"
#include "backends/common/layout_kernels.h"

namespace sphereflake::bvh {

/// One layout's walks for one ISA; each call handles a whole batch of rays. Built on the
/// host side (Embree's builder), so no `build`.
template <typename Tree>
using BvhKernels = LayoutKernels<Tree>;

// Per ISA: <SPHEREFLAKE_KERNELS>_<layout>, e.g. bvh_kernels_avx2_bvh8 (SPHEREFLAKE_BVH_ENTRY).
BvhKernels<Bvh2Tree> bvh_kernels_sse2_bvh2();
BvhKernels<Bvh2Tree> bvh_kernels_avx2_bvh2();
BvhKernels<Bvh2Tree> bvh_kernels_avx512_bvh2();
BvhKernels<WideTree<4>> bvh_kernels_sse2_bvh4();
BvhKernels<WideTree<4>> bvh_kernels_avx2_bvh4();
BvhKernels<WideTree<4>> bvh_kernels_avx512_bvh4();
BvhKernels<WideTree<8>> bvh_kernels_sse2_bvh8();
BvhKernels<WideTree<8>> bvh_kernels_avx2_bvh8();
BvhKernels<WideTree<8>> bvh_kernels_avx512_bvh8();

/// The walks of `Tree`'s layout, one per ISA: BvhVariants<Tree>::kAll.
template <typename Tree>
struct BvhVariants;
template <>
struct BvhVariants<Bvh2Tree> {
    static constexpr KernelVariants<BvhKernels<Bvh2Tree>> kAll{
        &bvh_kernels_sse2_bvh2, &bvh_kernels_avx2_bvh2, &bvh_kernels_avx512_bvh2};
};
template <>
struct BvhVariants<WideTree<4>> {
    static constexpr KernelVariants<BvhKernels<WideTree<4>>> kAll{
        &bvh_kernels_sse2_bvh4, &bvh_kernels_avx2_bvh4, &bvh_kernels_avx512_bvh4};
};
template <>
struct BvhVariants<WideTree<8>> {
    static constexpr KernelVariants<BvhKernels<WideTree<8>>> kAll{
        &bvh_kernels_sse2_bvh8, &bvh_kernels_avx2_bvh8, &bvh_kernels_avx512_bvh8};
};

}  // namespace sphereflake::bvh
