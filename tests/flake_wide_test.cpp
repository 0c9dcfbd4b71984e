// flake-wide: the same pictures as skiparray at every ISA and walk, its options, its size and
// its counters. (Seeded-ray exactness against the oracle is in conformance_test.cpp.)

#include <gtest/gtest.h>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "core/flake.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

// Primary rays go to the packet walk under walk=auto, so both walks meet coherent rays here.
// Levels 1-6 for every layout: layout_variants_test.cpp; here the deeper ones.
TEST(FlakeWide, EveryIsaAndWalkRendersSkipArraysPicture) {
    for (int level = 7; level <= 8; ++level) {
        const View view{96, 96, level == 8 ? 1 : 4};
        const Image want = test::render_with("skiparray", level, view);
        std::vector<std::string> specs = test::variant_specs("flake-wide");
        specs.push_back("flake-wide");
        for (const std::string& spec : specs) {
            const Image got = test::render_with(spec, level, view);
            for (std::size_t i = 0; i < want.mean.size(); ++i)
                ASSERT_EQ(want.mean[i], got.mean[i])
                    << spec << " level " << level << " pixel " << i;
        }
    }
}

// (Every layout's ISA choice and shared options: layout_variants_test.cpp.)
TEST(FlakeWide, OptionsAreChecked) {
    EXPECT_EQ(check_backend_spec("flake-wide:isa=sse2,walk=single"), "");
    EXPECT_NE(check_backend_spec("flake-wide:walk=zigzag").find("walk=auto|single|packet"),
              std::string::npos);
    // Four rays in flight is the walk's, not an option (measured: other counts gain nothing).
    EXPECT_NE(check_backend_spec("flake-wide:flight=2"), "");
}

TEST(FlakeWide, TwelveBytesASphere) {
    for (int level = 4; level <= 9; ++level) {
        const auto& info = *find_backend("flake-wide");
        EXPECT_LE(double(info.estimate_bytes(level)) / double(flake_sphere_count(level)), 12.0)
            << "level " << level;
    }
    const auto backend = test::build_backend("flake-wide", 4);
    // What was allocated: 91 families of 108 bytes, within the estimate.
    EXPECT_EQ(backend->stats().memory_bytes, 91u * 108u);
    EXPECT_LE(backend->stats().memory_bytes, find_backend("flake-wide")->estimate_bytes(4));
    EXPECT_EQ(backend->stats().node_count, flake_sphere_count(3));  // one family per inner node
}

// A ray down the axis towards the root meets it first: one family opened for the children it
// passes, whatever the walk; packets count their families once per packet as well, and test
// only the children their beam comes near.
TEST(FlakeWide, CountsFamiliesAndTests) {
    std::vector<Ray> rays(64, Ray{glm::dvec3(0, 0, -4.5), glm::dvec3(0, 0, 1)});
    for (const std::string& spec : test::variant_specs("flake-wide")) {
        const auto backend = test::build_backend(spec, 4);
        const auto counts = backend->count_traversal(rays, false);
        ASSERT_TRUE(counts) << spec;
        EXPECT_EQ(counts->rays, rays.size()) << spec;
        EXPECT_GE(counts->nodes, rays.size()) << spec;
        EXPECT_GT(counts->bound_tests, 0u) << spec;
        if (spec.find("packet") != std::string::npos) {
            EXPECT_GT(counts->packets, 0u) << spec;
            EXPECT_LE(counts->packet_nodes, counts->nodes) << spec;
            // Identical rays make a beam of no width: each ray tests only the children the
            // beam comes near, fewer than all nine of every family it opens.
            EXPECT_GT(counts->sphere_tests, 0u) << spec;
            EXPECT_LT(counts->sphere_tests, 9 * counts->nodes) << spec;
        } else {
            EXPECT_EQ(counts->sphere_tests, 9 * counts->nodes) << spec;
            EXPECT_EQ(counts->packets, 0u) << spec;
        }
    }
}

// Rays leaving nearby points of one sphere in scattered directions, as reflections do, walk
// as packets under walk=auto that hand their rays to single walks where they part: as many
// packets as walk=packet's, fewer packet visits. (Their answers: conformance_test.cpp.)
TEST(FlakeWide, ScatteredPacketsSplitIntoSingleWalks) {
    const std::vector<Ray> rays = test::random_rays(test::RayOrigins::kScattered, 1024, 7, 5);
    const auto split = test::build_backend("flake-wide", 5)->count_traversal(rays, false);
    const auto whole =
        test::build_backend("flake-wide:walk=packet", 5)->count_traversal(rays, false);
    ASSERT_TRUE(split && whole);
    EXPECT_GT(split->packets, 0u);
    EXPECT_EQ(split->packets, whole->packets);
    EXPECT_LT(split->packet_nodes, whole->packet_nodes);
}

// A ray's ignored id is a 64-bit SphereId; the stored layout keeps 32-bit ids. An id beyond 32
// bits names no stored sphere, so it must ignore nothing: cut to its low 32 bits it would
// ignore the sphere with that number, in every walk, packet or single.
TEST(FlakeWide, AnIgnoredIdBeyond32BitsIgnoresNothing) {
    const Ray down{glm::dvec3(0, 0, -4.5), glm::dvec3(0, 0, 1)};
    const auto oracle = test::build_backend("bruteforce", 3);
    Hit expected;
    oracle->intersect({&down, 1}, {&expected, 1});
    ASSERT_TRUE(expected.hit());
    std::vector<Ray> rays(8, down);
    for (Ray& r : rays) r.ignore_sphere = (SphereId{1} << 32) + expected.sphere;
    std::vector<std::string> specs = test::variant_specs("flake-wide");
    specs.push_back("flake-wide");
    for (const std::string& spec : specs) {
        const auto backend = test::build_backend(spec, 3);
        std::vector<Hit> hits(rays.size());
        backend->intersect(rays, hits);
        std::vector<std::uint8_t> blocked(rays.size());
        backend->occluded(rays, blocked);
        for (std::size_t k = 0; k < rays.size(); ++k) {
            EXPECT_EQ(hits[k].sphere, expected.sphere) << spec << " ray " << k;
            EXPECT_EQ(hits[k].t, expected.t) << spec << " ray " << k;
            EXPECT_EQ(blocked[k], 1u) << spec << " ray " << k;
        }
    }
}

}  // namespace
}  // namespace sphereflake
