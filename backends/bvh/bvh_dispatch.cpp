#include "backends/bvh/bvh_kernels.h"

namespace sphereflake::bvh {
namespace {

template <typename Tree>
BvhKernels<Tree> pick(Isa isa, BvhKernels<Tree> (*sse2)(), BvhKernels<Tree> (*avx2)(),
                      BvhKernels<Tree> (*avx512)()) {
    switch (isa) {
        case Isa::kAvx512:
            return avx512();
        case Isa::kAvx2:
            return avx2();
        case Isa::kSse2:
            break;
    }
    return sse2();
}

}  // namespace

template <>
BvhKernels<Bvh2Tree> bvh_kernels(Isa isa) {
    return pick(isa, &bvh_kernels_sse2_bvh2, &bvh_kernels_avx2_bvh2, &bvh_kernels_avx512_bvh2);
}

template <>
BvhKernels<WideTree<4>> bvh_kernels(Isa isa) {
    return pick(isa, &bvh_kernels_sse2_bvh4, &bvh_kernels_avx2_bvh4, &bvh_kernels_avx512_bvh4);
}

template <>
BvhKernels<WideTree<8>> bvh_kernels(Isa isa) {
    return pick(isa, &bvh_kernels_sse2_bvh8, &bvh_kernels_avx2_bvh8, &bvh_kernels_avx512_bvh8);
}

}  // namespace sphereflake::bvh
