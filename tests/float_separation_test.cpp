// How deep float centres still separate neighbouring spheres: the measurement behind
// kMaxProceduralLevel, the deepest level flake-procedural takes (docs/layouts.md, "Float
// separation limit").
//
// The criterion, for every family (a node and its 9 children): every child still touches its
// parent to within its own radius, | |fc - fp| - (R + r) | < r with fc, fp the float centres
// and R, r the radii (children touch their parents exactly in double). A child off by more
// floats free of its parent or sinks into it: the flake's one geometric rule is lost. (It
// implies fc != fp.) Siblings are no test: in the 2005 scene a short ring frame squeezes
// some rings so far that siblings overlap from depth 3 on and lie as little as 0.08 r apart,
// so their float centres may coincide where their spheres are one in all but name
// (counted below: a few families in 10,000 at depths 14-15, then most of them).

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec3.hpp>

#include "core/flake.h"
#include "core/flake_bounds.h"
#include "core/seeded_random.h"

namespace sphereflake {
namespace {

constexpr int kDeepest = 18;  // depths measured (the radii past FlakeLayout's table)

/// The generator's radii, (r * 1) / 3 per depth, down to kDeepest.
std::vector<double> radii() {
    std::vector<double> r(kDeepest + 1, 1.0);
    for (int d = 1; d <= kDeepest; ++d) r[d] = (r[d - 1] * 1) / 3;
    return r;
}

/// A centre as every float layout stores it, back in double for the measurement. Out of
/// line on purpose: GCC 12.2 at -O2 vectorises (double)(float) of an x, y pair into a plain
/// copy (the rounding is lost; measured while writing this test), so the round trip must not
/// happen inside one function.
[[gnu::noinline]] glm::vec3 stored_center(const glm::dvec3& c) {
    return glm::vec3(c);
}

double length(const glm::dvec3& v) {
    return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

struct Separation {
    double contact_error = 0;  ///< largest | |fc - fp| - (R + r) | / r
    double shift = 0;          ///< largest |fc - c| / r of a child
    int on_parent = 0;         ///< families with a child's float centre on its parent's
    int twins = 0;             ///< families with two siblings' float centres equal
    int detached = 0;          ///< families with a child off its parent by r or more
};

/// The families whose children lie at `depth`, `samples` of them on seeded random paths from
/// the root (child 0-8 at each step), placed by the generator's own place_children().
Separation measure(int depth, int samples, std::uint64_t seed) {
    const std::vector<double> r = radii();
    SeededRandom random(seed);
    Separation s;
    for (int k = 0; k < samples; ++k) {
        glm::dvec3 center(0.0), axis = flake_root_axis();
        for (int d = 1; d < depth; ++d) {
            const auto step =
                detail::place_children(Placement::k2005, center, axis, r[d - 1] + r[d]);
            const auto& child = step[random.below(9)];
            center = child.center, axis = child.axis;
        }
        const auto children =
            detail::place_children(Placement::k2005, center, axis, r[depth - 1] + r[depth]);
        glm::dvec3 f[10];
        f[9] = glm::dvec3(stored_center(center));
        bool detached = false;
        for (int i = 0; i < 9; ++i) {
            f[i] = glm::dvec3(stored_center(children[i].center));
            const double error = std::abs(length(f[i] - f[9]) - (r[depth - 1] + r[depth]));
            s.contact_error = std::max(s.contact_error, error / r[depth]);
            s.shift = std::max(s.shift, length(f[i] - children[i].center) / r[depth]);
            detached |= !(error < r[depth]);
        }
        bool on_parent = false, twins = false;
        for (int i = 0; i < 9; ++i) {
            on_parent |= f[i] == f[9];
            for (int j = i + 1; j < 9; ++j) twins |= f[i] == f[j];
        }
        s.on_parent += on_parent;
        s.twins += twins;
        s.detached += detached;
    }
    return s;
}

TEST(FloatSeparation, HoldsDownToTheProceduralLimitAndNotOneLevelMore) {
    constexpr int kSamples = 10000;
    std::printf(
        "depth (level)  radius     contact error  shift     on parent  twins  detached"
        "  (of %d families)\n",
        kSamples);
    for (int depth = 9; depth <= kDeepest - 1; ++depth) {
        const Separation s = measure(depth, kSamples, 1000 + depth);
        std::printf("%5d (%2d)     %.3e  %8.4f r     %7.4f r  %5d      %5d  %5d\n", depth,
                    depth + 1, radii()[depth], s.contact_error, s.shift, s.on_parent, s.twins,
                    s.detached);
        if (depth + 1 <= kMaxProceduralLevel) {
            EXPECT_LT(s.contact_error, 1.0) << "depth " << depth;
            EXPECT_EQ(s.detached, 0) << "depth " << depth;
            EXPECT_EQ(s.on_parent, 0) << "depth " << depth;
        }
        if (depth + 1 == kMaxProceduralLevel + 1) {
            EXPECT_GT(s.detached, kSamples / 100) << "the limit could go one level deeper";
        }
    }
}

// Sampling aside, the deepest level holds for every family: no centre coordinate reaches 2
// (the flake's extent is below 2), where float's spacing is 2^-23, so rounding moves a centre
// by at most sqrt(3) 2^-24 and a contact by at most twice that, 2.06e-7, below the radius of
// the deepest spheres, 2.09e-7 (and three times the radius one level deeper). SPD's flake is
// the same argument halved, exactly in binary: extent below 1, spacing 2^-24, worst contact
// error 1.03e-7 against a deepest radius of 1.05e-7; so flake-procedural takes level 15 on
// both scenes.
TEST(FloatSeparation, RoundingCannotDetachAChildAtTheDeepestLevel) {
    for (const Placement placement : {Placement::k2005, Placement::kSpd}) {
        const FlakeLayout layout(kMaxProceduralLevel, placement);
        const double extent = subtree_extent(layout.depth(0));
        const double bound = placement == Placement::kSpd ? 1.0 : 2.0;
        EXPECT_LT(extent, bound) << to_string(placement);
        // Float spacing below `bound` is bound * 2^-24; a centre moves by half of it per
        // coordinate.
        const double worst_contact_error = 2 * std::sqrt(3.0) * bound * 0x1p-25;
        const double deepest_radius = layout.depth(kMaxProceduralLevel - 1).radius;
        EXPECT_LT(worst_contact_error, deepest_radius) << to_string(placement);
        EXPECT_GT(worst_contact_error, deepest_radius / 3) << to_string(placement);
    }
}

}  // namespace
}  // namespace sphereflake
