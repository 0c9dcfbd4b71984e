// skiparray's ISA variants: the options, the ISA it reports, and the same picture at every
// ISA this machine runs. (Seeded-ray exactness against the oracle is in conformance_test.cpp.)

#include <gtest/gtest.h>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "tests/flake_wide_specs.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

TEST(SkipArrayIsa, OptionsAreChecked) {
    EXPECT_EQ(check_backend_spec("skiparray:isa=sse2"), "");
    EXPECT_NE(check_backend_spec("skiparray:isa=neon").find("allowed: sse2, avx2, avx512"),
              std::string::npos);
    EXPECT_NE(check_backend_spec("skiparray:compact").find("allowed: isa=sse2|avx2|avx512"),
              std::string::npos);
    for (Isa isa : {Isa::kAvx2, Isa::kAvx512}) {
        const std::string spec = "skiparray:isa=" + std::string(isa_name(isa));
        if (cpu_supports(isa))
            EXPECT_EQ(check_backend_spec(spec), "");
        else
            EXPECT_NE(check_backend_spec(spec).find("this CPU lacks it"), std::string::npos);
    }
}

TEST(SkipArrayIsa, ReportsTheIsaItRuns) {
    EXPECT_EQ(create_backend("skiparray")->isa(), isa_name(best_isa()));
    EXPECT_EQ(create_backend("skiparray:isa=sse2")->isa(), "sse2");
}

// The SSE2 walk (four lanes) is the reference: the wider packets skip different subtrees but
// must find the same spheres at the same distances.
TEST(SkipArrayIsa, EveryIsaRendersTheSamePicture) {
    for (int level = 1; level <= 7; ++level) {
        const View view{level <= 6 ? 160 : 96, level <= 6 ? 120 : 96, 4};
        const Image want = test::render_with("skiparray:isa=sse2", level, view);
        for (const std::string& spec : test::skiparray_specs()) {
            const Image got = test::render_with(spec, level, view);
            for (std::size_t i = 0; i < want.mean.size(); ++i)
                ASSERT_EQ(want.mean[i], got.mean[i])
                    << spec << " level " << level << " pixel " << i;
        }
    }
}

}  // namespace
}  // namespace sphereflake
