// SPD's placement rule (SPD-BALLS.md, "Construction"): the facts its sheet states about the
// balls flake, checked against the generator.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/flake.h"

namespace sphereflake {
namespace {

std::vector<FlakeNode> generate_spd(int level) {
    const FlakeLayout layout(level, Placement::kSpd);
    std::vector<FlakeNode> nodes(layout.sphere_count());
    generate_flake(layout, [&](const FlakeNode& n) { nodes[n.index] = n; });
    return nodes;
}

// The sheet's 9 directions, to its 6 digits: the root's children sit 4r/3 = 2/3 along them.
TEST(SpdPlacement, RootChildrenFollowTheNineDirections) {
    const double o[9][3] = {
        {0.408248, 0.408248, 0.816497},  {0.965926, 0.258819, 0},   {0.258819, 0.965926, 0},
        {-0.557678, 0.149429, 0.816497}, {-0.707107, 0.707107, 0},  {-0.965926, -0.258819, 0},
        {0.149429, -0.557678, 0.816497}, {-0.258819, -0.965926, 0}, {0.707107, -0.707107, 0}};
    const std::vector<FlakeNode> nodes = generate_spd(2);
    ASSERT_EQ(nodes.size(), 10u);
    EXPECT_EQ(nodes[0].center, glm::dvec3(0.0));
    EXPECT_EQ(nodes[0].radius, 0.5);
    for (int i = 0; i < 9; ++i) {
        const FlakeNode& n = nodes[static_cast<std::size_t>(1 + i)];
        EXPECT_NEAR(n.radius, 0.5 / 3, 1e-15);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(n.center[k], (2.0 / 3.0) * o[i][k], 1e-6) << "child " << i;
    }
}

/// How often the frames of a `level` flake's inner nodes take SPD's two special branches:
/// the turn by pi about Y (axis z <= -0.9999), and the identity (z >= 0.9999; the root's
/// included, counted apart).
struct Branches {
    int flipped = 0, identity = 0, identity_below_root = 0;
};

void count_branches(const glm::dvec3& center, const glm::dvec3& axis, int depth,
                    const FlakeLayout& layout, Branches& b) {
    if (depth + 1 >= layout.level()) return;
    if (axis.z <= -0.9999) ++b.flipped;
    if (axis.z >= 0.9999) ++b.identity, b.identity_below_root += depth > 0;
    for (const auto& child : detail::place_children(Placement::kSpd, center, axis,
                                                    layout.depth(depth + 1).distance))
        count_branches(child.center, child.axis, depth + 1, layout, b);
}

// The sheet: "with 0.9999 the SF 3 and SF 4 flakes use the pi-about-Y branch 6 and 12 times
// and the identity below the root 7 and 13 times" (SF = level - 1). Measured here: 7 and 13
// identities with the root's, 6 and 12 below it (one per turn about Y, by the flake's
// symmetry), so the sheet's figures count the root's frame too.
TEST(SpdPlacement, FramesTakeTheSpecialBranchesAsSpdCounts) {
    const int want[][3] = {{4, 6, 7}, {5, 12, 13}};
    for (const auto& [level, flipped, identity] : want) {
        const FlakeLayout layout(level, Placement::kSpd);
        Branches b;
        count_branches(glm::dvec3(0.0), layout.root_axis(), 0, layout, b);
        EXPECT_EQ(b.flipped, flipped) << "level " << level;
        EXPECT_EQ(b.identity, identity) << "level " << level;
        EXPECT_EQ(b.identity_below_root, identity - 1) << "level " << level;
    }
}

// Siblings touch their parent (centre distance = r + r/3) and SPD's counts hold.
TEST(SpdPlacement, ChildrenTouchTheirParentAndCountsAreSpds) {
    const int counts[] = {1, 10, 91, 820, 7381};
    for (int level = 1; level <= 5; ++level)
        EXPECT_EQ(FlakeLayout(level, Placement::kSpd).sphere_count(),
                  std::uint64_t(counts[level - 1]));
    const std::vector<FlakeNode> nodes = generate_spd(4);
    const FlakeLayout layout(4, Placement::kSpd);
    // A node's parent is the nearest earlier node one depth up (pre-order).
    std::vector<std::size_t> last_at_depth(4, 0);
    double worst = 0;
    for (const FlakeNode& n : nodes) {
        last_at_depth[static_cast<std::size_t>(n.depth)] = n.index;
        if (n.depth == 0) continue;
        const FlakeNode& p = nodes[last_at_depth[static_cast<std::size_t>(n.depth - 1)]];
        const glm::dvec3 d = n.center - p.center;
        worst = std::max(worst, std::abs(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) -
                                         (p.radius + n.radius)));
    }
    EXPECT_LT(worst, 1e-15);
    EXPECT_EQ(layout.depth(1).distance, 0.5 * (1.0 + 1.0 / 3.0));
}

}  // namespace
}  // namespace sphereflake
