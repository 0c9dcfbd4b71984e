// The wide flake's walks for one ISA: compiled once per variant (isa_variants.cmake) with
// SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it. Its family source is the stored
// families (wide_source.h); its packet hits keep 32-bit ids in lanes.

#include "backends/common/nine_groups.h"
#include "backends/flake-wide/wide_source.h"

namespace sphereflake::wide {
namespace SPHEREFLAKE_ISA_NS {
namespace {

constexpr int W = kWidth;

using Walk = NineWalk<WideScene, StoredFamilies, LaneHits<W>>;
using Queries = GroupQueries<WideScene, Walk>;

}  // namespace

void build_families(const FlakeLayout& layout, Family* families);  // wide_build.cpp
}  // namespace SPHEREFLAKE_ISA_NS

WideKernels SPHEREFLAKE_KERNELS() {
    return SPHEREFLAKE_ISA_NS::Queries::kernels(&SPHEREFLAKE_ISA_NS::build_families);
}

}  // namespace sphereflake::wide
