// Every compiled variant of every layout the registry lists (each ISA this CPU runs, each
// walk where the layout has walks: BackendInfo::variant_options), so that a new layout is
// covered by its registry entry alone: the same picture as the default backend, the ISA it
// was asked for, options checked, and its work counted. (Seeded-ray exactness against the
// oracle is in conformance_test.cpp, from the same registry.)

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

class LayoutVariants : public testing::TestWithParam<std::string> {};

// Primary rays go to the packet walk under walk=auto, so forced walks meet coherent rays here
// (levels 7 and 8: the layouts' own tests).
TEST_P(LayoutVariants, RenderTheDefaultBackendsPicture) {
    const BackendInfo& info = *find_backend(GetParam());
    ASSERT_FALSE(info.tolerance_vs_default) << "a layout with variants promises the picture";
    std::vector<std::string> specs = test::variant_specs(info.key);
    specs.push_back(info.key);
    for (int level = 1; level <= std::min(6, info.max_level); ++level) {
        const View view{160, 120, 4};
        const Image want = test::render_with(std::string(kDefaultBackend), level, view);
        for (const std::string& spec : specs) {
            const Image got = test::render_with(spec, level, view);
            ASSERT_EQ(want.mean.size(), got.mean.size());
            for (std::size_t i = 0; i < want.mean.size(); ++i)
                ASSERT_EQ(want.mean[i], got.mean[i])
                    << spec << " level " << level << " pixel " << i;
        }
    }
}

// The widest ISA the CPU runs unless the spec forces one.
TEST_P(LayoutVariants, ReportTheIsaTheyRun) {
    EXPECT_EQ(create_backend(GetParam())->isa(), isa_name(best_isa()));
    for (const std::string& spec : test::variant_specs(GetParam())) {
        const std::size_t isa = spec.find("isa=") + 4;
        EXPECT_EQ(create_backend(spec)->isa(), spec.substr(isa, spec.find(',', isa) - isa))
            << spec;
    }
}

// Every variant is a good spec; an ISA no build has, one this CPU lacks, an option given twice
// and a stray comma are bad input naming what is allowed.
TEST_P(LayoutVariants, OptionsAreChecked) {
    const std::string key = GetParam();
    for (const std::string& spec : test::variant_specs(key))
        EXPECT_EQ(check_backend_spec(spec), "") << spec;
    EXPECT_NE(check_backend_spec(key + ":isa=neon").find("allowed: sse2, avx2, avx512"),
              std::string::npos);
    for (Isa isa : {Isa::kAvx2, Isa::kAvx512}) {
        if (cpu_supports(isa)) continue;
        EXPECT_NE(check_backend_spec(key + ":isa=" + std::string(isa_name(isa)))
                      .find("this CPU lacks it"),
                  std::string::npos);
    }
    for (const std::string& bad : {key + ":isa=sse2,isa=sse2", key + ":isa=sse2,", key + ":x"})
        EXPECT_NE(check_backend_spec(bad).find("allowed: isa=sse2|avx2|avx512"),
                  std::string::npos)
            << bad;
}

// The counting pass of every variant sees every ray and does some work for those that hit.
TEST_P(LayoutVariants, CountTheirWork) {
    const std::vector<Ray> rays =
        test::random_rays(test::RayOrigins::kOutside, 500, 20261216, 4);
    for (const std::string& spec : test::variant_specs(GetParam())) {
        const auto backend = test::build_backend(spec, 4);
        for (const bool any_hit : {false, true}) {
            const auto counts = backend->count_traversal(rays, any_hit);
            ASSERT_TRUE(counts) << spec;
            EXPECT_EQ(counts->rays, rays.size()) << spec;
            EXPECT_GT(counts->nodes, 0u) << spec;
            EXPECT_GT(counts->sphere_tests, 0u) << spec;
            EXPECT_GT(counts->bound_tests, 0u) << spec;
        }
    }
}

// The counters mean one thing in every backend that counts (docs/layouts.md, "Counters"): a
// node is a visit, a bound test one ray against one bounding volume (a box, a bounding
// sphere, a lane of a wide test), a sphere test one ray against one sphere. Every backend
// with bounds counts them; the brute-force oracles have none.
TEST(Counters, EveryBackendThatCountsCountsItsBoundTests) {
    const std::vector<Ray> rays =
        test::random_rays(test::RayOrigins::kOutside, 300, 20261216, 3);
    for (const BackendInfo& info : backend_registry()) {
        const auto backend = test::build_backend(info.key, 3);
        const auto counts = backend->count_traversal(rays, false);
        if (!counts) continue;
        // embree-user's callbacks count their sphere tests; Embree's walk is not counted.
        EXPECT_EQ(counts->walk_counted, info.key != "embree-user") << info.key;
        const bool has_bounds =
            info.key.rfind("bruteforce", 0) != 0 && info.key != "embree-user";
        EXPECT_EQ(counts->bound_tests > 0, has_bounds) << info.key;
        EXPECT_GT(counts->sphere_tests, 0u) << info.key;
    }
}

std::vector<std::string> layouts() {
    std::vector<std::string> keys;
    for (const BackendInfo& info : backend_registry())
        if (!info.variant_options.empty()) keys.push_back(info.key);
    return keys;
}

INSTANTIATE_TEST_SUITE_P(Registry, LayoutVariants, testing::ValuesIn(layouts()),
                         [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name)
                                 if (c == '-') c = '_';
                             return name;
                         });

// The registry's variants are what the layouts were built with: every ISA this CPU runs,
// and both forced walks for the layouts that have walks.
TEST(LayoutVariantsRegistry, EveryLayoutHasAVariantPerIsaAndWalk) {
    std::size_t isas = 0;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) isas += cpu_supports(isa);
    for (const char* key : {"skiparray", "bvh2", "bvh4", "bvh8"})
        EXPECT_EQ(test::variant_specs(key).size(), isas) << key;
    for (const char* key : {"flake-wide", "flake-procedural"})
        EXPECT_EQ(test::variant_specs(key).size(), 2 * isas) << key;
    EXPECT_EQ(test::variant_specs("flake-wide").front(), "flake-wide:isa=sse2,walk=single");
    EXPECT_TRUE(test::variant_specs("bruteforce").empty());
    EXPECT_TRUE(test::variant_specs("embree-user").empty());
}

}  // namespace
}  // namespace sphereflake
