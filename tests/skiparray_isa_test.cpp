// skiparray's ISA variants: the options it refuses, and the same picture at every ISA this
// machine runs at a level the registry-wide variant tests leave out. (Seeded-ray exactness
// against the oracle is in conformance_test.cpp.)

#include <gtest/gtest.h>

#include "backends/registry.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

TEST(SkipArrayIsa, TakesNoWalkOptions) {
    EXPECT_EQ(check_backend_spec("skiparray:isa=sse2"), "");
    for (const char* spec :
         {"skiparray:walk=single", "skiparray:flight=2", "skiparray:compact"})
        EXPECT_TRUE(check_backend_spec(spec).ends_with("allowed: isa=sse2|avx2|avx512"))
            << spec << ": " << check_backend_spec(spec);
}

// The SSE2 walk (four lanes) is the reference: the wider packets skip different subtrees but
// must find the same spheres at the same distances. Levels 1-6 for every layout:
// layout_variants_test.cpp; here level 7.
TEST(SkipArrayIsa, EveryIsaRendersTheSamePicture) {
    const View view{96, 96, 4};
    const Image want = test::render_with("skiparray:isa=sse2", 7, view);
    for (const std::string& spec : test::variant_specs("skiparray")) {
        const Image got = test::render_with(spec, 7, view);
        for (std::size_t i = 0; i < want.mean.size(); ++i)
            ASSERT_EQ(want.mean[i], got.mean[i]) << spec << " level 7 pixel " << i;
    }
}

}  // namespace
}  // namespace sphereflake
