#include "backends/bvh/bvh_kernels.h"

namespace sphereflake::bvh {

template <>
BvhKernels<Bvh2Tree> bvh_kernels(Isa isa) {
    return pick_variant(isa, &bvh_kernels_sse2_bvh2, &bvh_kernels_avx2_bvh2,
                        &bvh_kernels_avx512_bvh2);
}

template <>
BvhKernels<WideTree<4>> bvh_kernels(Isa isa) {
    return pick_variant(isa, &bvh_kernels_sse2_bvh4, &bvh_kernels_avx2_bvh4,
                        &bvh_kernels_avx512_bvh4);
}

template <>
BvhKernels<WideTree<8>> bvh_kernels(Isa isa) {
    return pick_variant(isa, &bvh_kernels_sse2_bvh8, &bvh_kernels_avx2_bvh8,
                        &bvh_kernels_avx512_bvh8);
}

}  // namespace sphereflake::bvh
