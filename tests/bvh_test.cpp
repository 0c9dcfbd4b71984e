// The generic SAH BVHs (bvh2, bvh4, bvh8) against the skip array: the same picture to the
// last bit at every level and builder setting, and counters that say what the walk did.

#include <gtest/gtest.h>

#include "backends/bvh/bvh_common.h"
#include "backends/bvh/bvh_nodes.h"
#include "backends/common/isa.h"
#include "backends/registry.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

constexpr const char* kKeys[] = {"bvh2", "bvh4", "bvh8"};

void expect_same_picture(const Image& want, const Image& got, const std::string& what) {
    ASSERT_EQ(want.mean.size(), got.mean.size()) << what;
    for (std::size_t i = 0; i < want.mean.size(); ++i)
        ASSERT_EQ(want.mean[i], got.mean[i]) << what << " pixel " << i;
}

// One sphere test, one tie rule, a box test that never loses a hit: skiparray's picture.
// Level 8 (5.4 M spheres, a few seconds a build) only for the widest layout; the benchmark
// checks every layout's answers against skiparray's at levels 3 to 9 before it times them.
TEST(Bvh, EveryWidthIsBitIdenticalToSkipArray) {
    for (int level = 1; level <= 8; ++level) {
        const View view{level <= 6 ? 160 : 96, level <= 6 ? 120 : 96, level == 8 ? 1 : 4};
        const Image ours = test::render_with("skiparray", level, view);
        for (const char* key : kKeys)
            if (level < 8 || std::string(key) == "bvh8")
                expect_same_picture(ours, test::render_with(key, level, view),
                                    std::string(key) + " level " + std::to_string(level));
    }
}

// Every ISA's walk (bvh8: two SSE quads with SSE2, one 8-lane register with AVX2 and AVX-512)
// rounds as scalar code: the same picture at every ISA the machine runs (levels 1-6 for
// every layout: layout_variants_test.cpp), bvh8 up to level 8.
TEST(Bvh, EveryIsaIsBitIdenticalToSkipArray) {
    const View view{96, 96, 1};
    const Image ours = test::render_with("skiparray", 8, view);
    for (const std::string& spec : test::variant_specs("bvh8"))
        if (spec != "bvh8:isa=" + std::string(isa_name(best_isa())))  // EveryWidth has it
            expect_same_picture(ours, test::render_with(spec, 8, view), spec + " level 8");
}

// A spec forces the ISA among the builder's settings; one the CPU lacks, or a name that is
// none, is bad input naming what is allowed (for every layout: layout_variants_test.cpp).
TEST(Bvh, IsaIsChosenAmongBuilderSettings) {
    EXPECT_EQ(create_backend("bvh4:leaf=2,isa=sse2,cost=2")->isa(), "sse2");
    EXPECT_NE(check_backend_spec("bvh8:leaf=2,isa=neon").find("allowed: sse2, avx2, avx512"),
              std::string::npos);
}

// Leaf sizes and SAH costs change the tree, never the answer.
TEST(Bvh, EveryBuilderSettingKeepsThePicture) {
    const View view{96, 72, 4};
    const Image ours = test::render_with("skiparray", 5, view);
    for (const char* spec : {"bvh2:leaf=1", "bvh2:leaf=16,cost=8", "bvh4:cost=0.5",
                             "bvh8:leaf=2", "bvh8:leaf=16,cost=4"})
        expect_same_picture(ours, test::render_with(spec, 5, view), spec);
}

TEST(Bvh, OptionsAreChecked) {
    EXPECT_EQ(check_backend_spec("bvh8:leaf=4,cost=2"), "");
    EXPECT_NE(check_backend_spec("bvh2:leaf=17").find("leaf=1..16"), std::string::npos);
    EXPECT_NE(check_backend_spec("bvh4:cost=x").find("'cost=x'"), std::string::npos);
    EXPECT_NE(check_backend_spec("bvh8:fast").find("allowed"), std::string::npos);
    EXPECT_EQ(find_backend("bvh8")->max_level, bvh::kMaxBvhLevel);
    EXPECT_THROW(test::build_backend("bvh2", bvh::kMaxBvhLevel + 1), std::invalid_argument);
}

// Wider nodes mean fewer node visits for the same rays; every ray that hits tests a sphere.
TEST(Bvh, CountsShrinkWithWidth) {
    const std::vector<Ray> rays =
        test::random_rays(test::RayOrigins::kOutside, 4000, 20261214, 5);
    double nodes[3] = {};
    for (int w = 0; w < 3; ++w) {
        const auto backend = test::build_backend(kKeys[w], 5);
        const auto counts = backend->count_traversal(rays, false);
        ASSERT_TRUE(counts) << kKeys[w];
        EXPECT_EQ(counts->rays, rays.size());
        std::vector<Hit> hits(rays.size());
        backend->intersect(rays, hits);
        std::uint64_t hit_count = 0;
        for (const Hit& h : hits) hit_count += h.hit();
        EXPECT_GE(counts->sphere_tests, hit_count) << kKeys[w];
        nodes[w] = double(counts->nodes) / double(rays.size());
        // Any-hit stops at the first sphere: never more work than closest hit.
        const auto any = backend->count_traversal(rays, true);
        EXPECT_LE(any->sphere_tests, counts->sphere_tests) << kKeys[w];
    }
    EXPECT_GT(nodes[0], nodes[1]);
    EXPECT_GT(nodes[1], nodes[2]);
}

// Axis-parallel rays make the slab test divide by zero (reciprocal +-inf, -inf for a
// direction of -0, which must pick the upper plane as near), and a ray lying in a box's
// face plane gives 0 * inf = NaN: along each sphere's centre line and in the planes of its
// own box's faces, in all six directions, every width answers as the oracle.
TEST(Bvh, AxisParallelRaysInBoxFacePlanesMatchTheOracle) {
    const int level = 4;
    const auto oracle = test::build_backend("bruteforce", level);
    const bvh::BuiltFlake flake = bvh::build_flake_bvh(FlakeLayout(level), BvhBuildSettings{});
    std::vector<Ray> rays;
    for (const bvh::LeafSphere& s : flake.by_id) {
        const BuildBox box = bvh::conservative_box(s, flake.radius);
        for (int axis = 0; axis < 3; ++axis)
            for (const double sign : {1.0, -1.0}) {
                const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                for (const double along_u :
                     {double(s.center[u]), double(box.lower[u]), double(box.upper[u])}) {
                    Ray ray;
                    ray.origin[axis] = -4.0 * sign;
                    ray.origin[u] = along_u;
                    ray.origin[v] = s.center[v];
                    // -0 across the ray when it runs backwards: its reciprocal is -inf.
                    ray.direction = glm::dvec3(std::copysign(0.0, sign));
                    ray.direction[axis] = sign;
                    rays.push_back(ray);
                }
            }
    }
    std::vector<Hit> want(rays.size());
    std::vector<std::uint8_t> want_any(rays.size());
    oracle->intersect(rays, want);
    oracle->occluded(rays, want_any);
    std::size_t hits = 0;
    for (const Hit& h : want) hits += h.hit();
    EXPECT_GT(hits, rays.size() / 3);
    for (const char* key : kKeys) {
        const auto backend = test::build_backend(key, level);
        std::vector<Hit> got(rays.size());
        std::vector<std::uint8_t> got_any(rays.size());
        backend->intersect(rays, got);
        backend->occluded(rays, got_any);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            ASSERT_EQ(got[i].sphere, want[i].sphere) << key << " ray " << i;
            if (want[i].hit()) {
                ASSERT_EQ(got[i].t, want[i].t) << key << " ray " << i;
            }
            ASSERT_EQ(got_any[i], want_any[i]) << key << " ray " << i;
        }
    }
}

}  // namespace
}  // namespace sphereflake
