// The procedural flake's walks for one ISA: compiled once per variant (isa_variants.cmake)
// with SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it. Its family source places each
// family during the walk (procedural_source.h); its packet hits keep 64-bit ids, lane by lane.

#include "backends/common/nine_groups.h"
#include "backends/flake-procedural/procedural_source.h"

namespace sphereflake::procedural {
namespace SPHEREFLAKE_ISA_NS {
namespace {

constexpr int W = kWidth;

using Walk = NineWalk<ProceduralScene, PlacedFamilies, ScalarHits<W, SphereId>>;
using Queries = GroupQueries<ProceduralScene, Walk>;

}  // namespace
}  // namespace SPHEREFLAKE_ISA_NS

ProceduralKernels SPHEREFLAKE_KERNELS() {
    return SPHEREFLAKE_ISA_NS::Queries::kernels();
}

}  // namespace sphereflake::procedural
