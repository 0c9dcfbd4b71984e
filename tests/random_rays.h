#pragma once
// Seeded random rays about the flake, the same on every machine: the generator is
// mt19937_64 and the doubles come from its bits, not from a library distribution.

#include <cstdint>
#include <random>
#include <vector>

#include "core/placement.h"
#include "core/ray.h"

namespace sphereflake::test {

/// Where the rays of a set start.
enum class RayOrigins {
    kOutside,  ///< 2.5 to 6 from the centre, aimed into the flake's ball
    kInside,   ///< anywhere in the flake's ball (inside spheres too), any direction
    kFar,      ///< 10^5 to 3 10^5 away (as Embree's tests do), aimed into the flake's ball
    kSurface,  ///< on a sphere of the flake, leaving it, ignoring it (as shadow rays do)
    /// Bundles of 16 rays (one packet of the widest walk), aligned to 16 in the set, that
    /// graze one sphere's silhouette within 1e-7 to 1e-2 of its radius, in or out: half
    /// the bundles fan out from one origin (as camera rays do), half run parallel from
    /// origins up to 1e-3 apart (as shadow rays do). The packet walk skips a family's
    /// children for a whole bundle when no ray can come near them; these rays check that
    /// it never skips one a ray would have hit.
    kGrazing,
    /// Bundles of 16 rays (aligned to 16) leaving points of one sphere near each other, in
    /// directions scattered over the hemisphere of each point's normal, ignoring the sphere:
    /// as the balls scene's reflections leave a sphere. Their packets split into single
    /// walks where the rays part (backends/common/nine_hand_off.h); these rays check that
    /// the hand-off is exact.
    kScattered,
};

const char* to_string(RayOrigins origins);

/// `count` rays of one kind; some carry a random segment (tnear, tfar) instead of (0, inf).
/// `kSurface`, `kGrazing` and `kScattered` need the level and placement to pick spheres from.
std::vector<Ray> random_rays(RayOrigins origins, std::size_t count, std::uint64_t seed,
                             int level, Placement placement = Placement::k2005);

}  // namespace sphereflake::test
