// flake-procedural: the same pictures as skiparray at every ISA and walk, the same work as
// flake-wide, its options and size, 64-bit sphere ids at level 12 and its level limit.
// (Seeded-ray exactness against the oracle is in conformance_test.cpp.)

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "core/flake.h"
#include "tests/cli_runner.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

// Primary rays go to the packet walk under walk=auto, so both walks meet coherent rays here;
// sizes and sample counts vary so that tiles end at odd places and all three grids are used.
TEST(FlakeProcedural, EveryIsaAndWalkRendersSkipArraysPicture) {
    struct Case {
        int level;
        View view;
    };
    const Case cases[] = {{1, {64, 48, 4}}, {2, {80, 60, 16}},  {3, {128, 96, 1}},
                          {4, {96, 72, 4}}, {5, {160, 120, 4}}, {6, {200, 150, 1}},
                          {6, {72, 56, 16}}};
    std::vector<std::string> specs = test::variant_specs("flake-procedural");
    specs.push_back("flake-procedural");
    for (const Case& c : cases) {
        const Image want = test::render_with("skiparray", c.level, c.view);
        for (const std::string& spec : specs) {
            const Image got = test::render_with(spec, c.level, c.view);
            ASSERT_EQ(want.mean.size(), got.mean.size());
            for (std::size_t i = 0; i < want.mean.size(); ++i)
                ASSERT_EQ(want.mean[i], got.mean[i])
                    << spec << " level " << c.level << " " << c.view.width << "x"
                    << c.view.height << " spp " << c.view.spp << " pixel " << i;
        }
    }
}

// The same float centres, bounds, tests and order as flake-wide's stored families: the same
// families visited and the same tests, ray by ray and packet by packet.
TEST(FlakeProcedural, DoesFlakeWidesWorkFamilyForFamily) {
    std::vector<Ray> rays = test::random_rays(test::RayOrigins::kOutside, 1500, 1205, 5);
    const std::vector<Ray> surface =
        test::random_rays(test::RayOrigins::kSurface, 500, 1206, 5);
    rays.insert(rays.end(), surface.begin(), surface.end());
    for (const char* walk : {"single", "packet"}) {
        const auto ours = test::build_backend(std::string("flake-procedural:walk=") + walk, 5);
        const auto wide = test::build_backend(std::string("flake-wide:walk=") + walk, 5);
        for (const bool any_hit : {false, true}) {
            const auto got = ours->count_traversal(rays, any_hit);
            const auto want = wide->count_traversal(rays, any_hit);
            ASSERT_TRUE(got && want);
            const std::string what = std::string(walk) + (any_hit ? " any hit" : " closest");
            EXPECT_EQ(got->rays, rays.size()) << what;
            EXPECT_GT(got->nodes, rays.size()) << what;
            EXPECT_EQ(got->nodes, want->nodes) << what;
            EXPECT_EQ(got->sphere_tests, want->sphere_tests) << what;
            EXPECT_EQ(got->bound_tests, want->bound_tests) << what;
            EXPECT_EQ(got->packets, want->packets) << what;
            EXPECT_EQ(got->packet_nodes, want->packet_nodes) << what;
        }
    }
}

TEST(FlakeProcedural, OptionsAreChecked) {
    EXPECT_EQ(check_backend_spec("flake-procedural:isa=sse2,walk=packet"), "");
    EXPECT_NE(check_backend_spec("flake-procedural:flight=2"), "");
    EXPECT_NE(
        check_backend_spec("flake-procedural:isa=neon").find("allowed: sse2, avx2, avx512"),
        std::string::npos);
    EXPECT_NE(
        check_backend_spec("flake-procedural:walk=zigzag").find("walk=auto|single|packet"),
        std::string::npos);
    EXPECT_EQ(create_backend("flake-procedural")->isa(), isa_name(best_isa()));
    EXPECT_EQ(create_backend("flake-procedural:isa=sse2")->isa(), "sse2");
}

// No sphere is stored: about a kilobyte of per-depth tables at every level, level 12
// included (the same bytes at every level).
TEST(FlakeProcedural, StoresNoSpheres) {
    const BackendInfo& info = *find_backend("flake-procedural");
    EXPECT_EQ(info.max_level, kMaxProceduralLevel);
    EXPECT_EQ(info.oracle, "bruteforce");
    for (int level : {1, 6, 12, kMaxProceduralLevel}) {
        EXPECT_LE(info.estimate_bytes(level), 2048u);
        EXPECT_EQ(info.estimate_bytes(level), info.estimate_bytes(1));
    }
    const auto backend = test::build_backend("flake-procedural", 12);
    EXPECT_EQ(backend->stats().sphere_count, 35303692060u);
    EXPECT_GT(backend->stats().memory_bytes, 0u);  // its per-depth tables, nothing per sphere
    EXPECT_LE(backend->stats().memory_bytes, 2048u);
    EXPECT_LE(backend->stats().memory_bytes, info.estimate_bytes(12));
}

// The last sphere in pre-order is the leaf reached by child 8 at every step: at level 12 its
// id, 35,303,692,059, needs 64 bits. A ray aimed back at it along its axis names it, and the
// shadow-ray rule ignores it by its whole id, not by the low 32 bits of it.
TEST(FlakeProcedural, NamesAndIgnoresSpheresBeyond32BitsAtLevel12) {
    constexpr int kLevel = 12;
    const FlakeLayout layout(kLevel);
    glm::dvec3 center(0.0), axis = flake_root_axis();
    SphereId id = 0;
    for (int d = 1; d < kLevel; ++d) {
        const auto children =
            detail::place_children(Placement::k2005, center, axis, layout.depth(d).distance);
        center = children[8].center, axis = children[8].axis;
        id += 1 + 8 * layout.depth(d).subtree_size;  // the pre-order offset of child 8
    }
    ASSERT_EQ(id, flake_sphere_count(kLevel) - 1);
    ASSERT_GT(id, SphereId{UINT32_MAX});
    const double r = layout.depth(kLevel - 1).radius;

    const auto backend = test::build_backend("flake-procedural", kLevel);
    const Ray toward{center + axis * (2.0 * r), -axis};
    Hit hit;
    backend->intersect(std::span(&toward, 1), std::span(&hit, 1));
    EXPECT_EQ(hit.sphere, id);
    EXPECT_NEAR(hit.t, r, 0.1 * r);

    // Out of the leaf from its centre: blocked by the leaf itself unless it is ignored.
    const auto blocked = [&](SphereId ignore) {
        const Ray out{center, axis, 0.0, kInfinity, ignore};
        std::uint8_t answer = 7;
        backend->occluded(std::span(&out, 1), std::span(&answer, 1));
        return int(answer);
    };
    EXPECT_EQ(blocked(id), 0);
    EXPECT_EQ(blocked(id & UINT32_MAX), 1);  // another sphere's id: the leaf still blocks
    EXPECT_EQ(blocked(kNoSphere), 1);
}

TEST(FlakeProcedural, LevelsPastTheFloatSeparationLimitAreRefused) {
    const std::string dir = test::make_temp_dir();
    const std::string deeper = std::to_string(kMaxProceduralLevel + 2);
    const test::CliRun run = test::run_cli(
        dir, {"render", "--backend", "flake-procedural", "--level", deeper, "--size", "8"});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("--level: level " + deeper +
                           " is deeper than flake-procedural's float centres can separate "
                           "(deepest: " +
                           std::to_string(kMaxProceduralLevel) + ")"),
              std::string::npos)
        << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    // The stored layouts keep their own limit, and info names both.
    const test::CliRun wide = test::run_cli(dir, {"render", "--level", "12", "--size", "8"});
    EXPECT_EQ(wide.exit_code, 2);
    EXPECT_NE(wide.err.find("takes levels 1 to 11, got 12"), std::string::npos) << wide.err;
    const test::CliRun info = test::run_cli(dir, {"info", "--level", "16"});
    EXPECT_EQ(info.exit_code, 0);
    EXPECT_NE(info.out.find("level 16: 231,627,523,606,480 spheres"), std::string::npos)
        << info.out;
    EXPECT_NE(info.out.find("not available above level " + std::to_string(kMaxProceduralLevel) +
                            ": deeper than flake-procedural's"),
              std::string::npos)
        << info.out;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sphereflake
