#pragma once
// Bounds of flake subtrees, for layouts tighter than the 2005 "2r".

#include <cmath>

#include "core/flake.h"
#include "core/float_ray.h"

namespace sphereflake {

/// Radius about a node's centre that holds its whole subtree: r (2 - 3^(1-h)) for height h.
/// A child sits at 4r/3 with radius r/3, so extent(h) <= 4r/3 + extent(h-1)/3 with extent(1)
/// = r; the bound is exact for h <= 2 and tends to the 2005 value 2r as h grows.
inline double subtree_extent(const FlakeDepth& depth) {
    return depth.radius * (2.0 - std::pow(3.0, 1 - depth.height));
}

/// A float radius that contains the double one after every centre has been rounded to float
/// and the float bound test has rounded too. The absolute term covers rounding of
/// coordinates of the flake's size (|c| <= 2, rebased origins within 3 of the centre:
/// a few ulps of 4 are about 2e-6); the relative term covers the radius' own rounding.
inline float padded_float_bound(double radius) {
    const double padded = radius * (1.0 + 0x1p-14) + 0x1p-18;
    return std::nextafter(static_cast<float>(padded), INFINITY);
}

/// The ball every float backend rebases far rays onto: the flake's extent is below 2.
inline constexpr SceneBall kFlakeSceneBall{2.0};

}  // namespace sphereflake
