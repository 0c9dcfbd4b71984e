// The generator against the 2005 sphere list, and the structural facts backends rely on.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/geometric.hpp>

#include "core/flake.h"
#include "core/flake_bounds.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

std::vector<FlakeNode> generate_all(int level) {
    const FlakeLayout layout(level);
    std::vector<FlakeNode> nodes(layout.sphere_count());
    std::vector<int> seen(nodes.size(), 0);
    generate_flake(layout, [&](const FlakeNode& n) {
        nodes[n.index] = n;
        ++seen[n.index];  // distinct slots per call: no race
    });
    for (std::size_t i = 0; i < seen.size(); ++i)
        EXPECT_EQ(seen[i], 1) << "slot " << i << " written " << seen[i] << " times";
    return nodes;
}

TEST(Generator, MatchesThe2005SphereListBitForBit) {
    std::ifstream list(test::reference_dir() + "/flake2005_l3_spheres.txt");
    ASSERT_TRUE(list) << "missing " << test::reference_dir() << "/flake2005_l3_spheres.txt";
    const std::vector<FlakeNode> nodes = generate_all(3);
    const FlakeLayout layout(3);
    std::size_t i = 0;
    for (std::string line; std::getline(list, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string x, y, z, r;
        std::uint64_t skip = 0;
        fields >> x >> y >> z >> r >> skip;
        ASSERT_LT(i, nodes.size());
        const FlakeNode& n = nodes[i];
        EXPECT_EQ(n.center.x, std::strtod(x.c_str(), nullptr)) << "sphere " << i;
        EXPECT_EQ(n.center.y, std::strtod(y.c_str(), nullptr)) << "sphere " << i;
        EXPECT_EQ(n.center.z, std::strtod(z.c_str(), nullptr)) << "sphere " << i;
        EXPECT_EQ(n.radius, std::strtod(r.c_str(), nullptr)) << "sphere " << i;
        EXPECT_EQ(layout.depth(n.depth).skip_2005, skip) << "sphere " << i;
        ++i;
    }
    EXPECT_EQ(i, nodes.size());
}

TEST(Generator, SphereCountsOfLevelsOneToSeven) {
    const std::uint64_t expected[] = {1, 10, 91, 820, 7381, 66430, 597871};
    for (int level = 1; level <= 7; ++level) {
        EXPECT_EQ(flake_sphere_count(level), expected[level - 1]);
        std::uint64_t count = 0;
        std::atomic<std::uint64_t> emitted{0};
        generate_flake(FlakeLayout(level), [&](const FlakeNode&) { ++emitted; });
        count = emitted;
        EXPECT_EQ(count, expected[level - 1]) << "level " << level;
    }
}

TEST(Generator, BreadthIndicesNumberEachDepthInParentOrder) {
    // Depth d holds breadth indices [(9^d - 1) / 8, (9^(d+1) - 1) / 8), each used once, and
    // child i of the node at breadth b sits at 9 b + 1 + i, its id at parent id + 1 + i * size.
    const int level = 5;
    const FlakeLayout layout(level);
    const std::vector<FlakeNode> nodes = generate_all(level);
    std::vector<std::uint64_t> id_of(nodes.size(), ~std::uint64_t(0));
    for (const FlakeNode& n : nodes) {
        ASSERT_GE(n.breadth_index, flake_sphere_count(n.depth));
        ASSERT_LT(n.breadth_index, flake_sphere_count(n.depth + 1));
        ASSERT_EQ(id_of[n.breadth_index], ~std::uint64_t(0)) << "used twice";
        id_of[n.breadth_index] = n.index;
    }
    for (std::uint64_t b = 0; b < flake_sphere_count(level - 1); ++b) {
        const FlakeNode& parent = nodes[id_of[b]];
        const std::uint64_t size = layout.depth(parent.depth + 1).subtree_size;
        for (std::uint64_t i = 0; i < 9; ++i)
            EXPECT_EQ(id_of[9 * b + 1 + i], parent.index + 1 + i * size);
    }
}

TEST(Generator, ParallelRunEqualsSerialRun) {
    std::vector<FlakeNode> serial;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        serial = generate_all(6);
    }
    const std::vector<FlakeNode> parallel = generate_all(6);
    ASSERT_EQ(serial.size(), parallel.size());
    for (std::size_t i = 0; i < serial.size(); ++i) {
        ASSERT_EQ(serial[i].center, parallel[i].center) << "sphere " << i;
        ASSERT_EQ(serial[i].radius, parallel[i].radius) << "sphere " << i;
        ASSERT_EQ(serial[i].depth, parallel[i].depth) << "sphere " << i;
        ASSERT_EQ(serial[i].breadth_index, parallel[i].breadth_index) << "sphere " << i;
    }
}

// Depth-first order: the slot a skip lands on is the next node that is not a descendant.
TEST(Generator, EverySkipLandsWhereItShould) {
    for (int level = 1; level <= 6; ++level) {
        const FlakeLayout layout(level);
        const std::vector<FlakeNode> nodes = generate_all(level);
        const std::uint64_t n = nodes.size();
        for (std::uint64_t i = 0; i < n; ++i) {
            const FlakeDepth& depth = layout.depth(nodes[i].depth);
            const std::uint64_t next = i + depth.subtree_size;
            ASSERT_LE(next, n);
            for (std::uint64_t k = i + 1; k < next; ++k)
                ASSERT_GT(nodes[k].depth, nodes[i].depth) << "level " << level << " node " << i;
            if (next < n) {
                ASSERT_LE(nodes[next].depth, nodes[i].depth) << "node " << i;
            }
            // 2005: a leaf moves on by one; an inner node below the root lands on its own
            // subtree's last leaf; the root's skip ends the walk.
            const std::uint64_t expected_skip =
                depth.height == 1 ? 1 : (i == 0 ? n : depth.subtree_size - 1);
            EXPECT_EQ(depth.skip_2005, expected_skip) << "level " << level << " node " << i;
        }
    }
}

// The float layout's bounds hold every descendant sphere, measured in double between the
// float-rounded centres as the float walk stores them.
TEST(Generator, EveryDescendantInsideItsAncestorsFloatBound) {
    for (int level = 1; level <= 6; ++level) {
        const FlakeLayout layout(level);
        const std::vector<FlakeNode> nodes = generate_all(level);
        std::vector<std::size_t> ancestors;
        double tightest = INFINITY;
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            while (!ancestors.empty() && nodes[ancestors.back()].depth >= nodes[i].depth)
                ancestors.pop_back();
            const glm::dvec3 c(glm::vec3(nodes[i].center));
            const double r = static_cast<float>(nodes[i].radius);
            for (std::size_t a : ancestors) {
                const glm::dvec3 ca(glm::vec3(nodes[a].center));
                const double bound =
                    padded_float_bound(subtree_extent(layout.depth(nodes[a].depth)));
                const double reach = glm::length(c - ca) + r;
                ASSERT_LE(reach, bound)
                    << "level " << level << " node " << i << " ancestor " << a;
                tightest = std::min(tightest, bound - reach);
            }
            ancestors.push_back(i);
        }
        if (level > 1) {
            EXPECT_GT(tightest, 0.0);
        }
    }
}

}  // namespace
}  // namespace sphereflake
