#pragma once
// How the procedural flake places a family during a walk: in double, from its parent's
// centre and axis with the generator's arithmetic (family_lanes.h), then rounded to float as
// the stored layouts round them, into the float registers the lane tests take. Per-ISA code.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "backends/common/double_lanes.h"
#include "backends/common/family_lanes.h"
#include "backends/common/family_visit.h"
#include "backends/common/sphere_lanes.h"
#include "backends/flake-procedural/procedural_scene.h"

namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS {

using namespace sphereflake::SPHEREFLAKE_ISA_NS;

/// Float registers that hold a family's 9 centres: 1 with AVX-512, 2 with AVX2, 3 with SSE2.
inline constexpr int kFloatChunks = kFamilyChunks<kWidth>;
static_assert(kWidth == 2 * kDoubleWidth, "a float register holds two of doubles");

/// The 9 float centres of a placed family, as the stored layouts round them, in the float
/// registers the lane tests take (lanes past 8 are padding).
struct FloatFamily {
    Floats<kWidth> x[kFloatChunks], y[kFloatChunks], z[kFloatChunks];
};

/// Places the children of the node at `center` with `axis` `distance` from it, in double
/// lanes with the generator's arithmetic (family_lanes.h), and rounds them to float.
[[gnu::always_inline]] inline void place_rounded_family(const ProceduralScene& s,
                                                        const glm::dvec3& center,
                                                        const glm::dvec3& axis, double distance,
                                                        PlacedFamily& placed,
                                                        FloatFamily& rounded) {
    HalfFloats fx[2 * kFloatChunks] = {}, fy[2 * kFloatChunks] = {}, fz[2 * kFloatChunks] = {};
    place_family(s.placement, center, axis, distance, placed,
                 [&](int c, Doubles cx, Doubles cy, Doubles cz) {
                     fx[c] = __builtin_convertvector(cx, HalfFloats);
                     fy[c] = __builtin_convertvector(cy, HalfFloats);
                     fz[c] = __builtin_convertvector(cz, HalfFloats);
                 });
    fx[kDoubleChunks][0] = static_cast<float>(placed.cx[8]);
    fy[kDoubleChunks][0] = static_cast<float>(placed.cy[8]);
    fz[kDoubleChunks][0] = static_cast<float>(placed.cz[8]);
    for (int c = 0; c < kFloatChunks; ++c) {
        rounded.x[c] = join_halves(fx[2 * c], fx[2 * c + 1]);
        rounded.y[c] = join_halves(fy[2 * c], fy[2 * c + 1]);
        rounded.z[c] = join_halves(fz[2 * c], fz[2 * c + 1]);
    }
}

/// Places the family of node `lane` of families[parent_depth] into families[parent_depth +
/// 1] (its double centres and axes, and its first id), and its float centres into `rounded`:
/// what a walk does when it visits that node, single ray or packet.
[[gnu::always_inline]] inline PlacedFamily& place_child_family(const ProceduralScene& s,
                                                               PlacedFamily* families,
                                                               int parent_depth, int lane,
                                                               FloatFamily& rounded) {
    const PlacedFamily& from = families[parent_depth];
    const auto j = static_cast<std::size_t>(lane);
    PlacedFamily& placed = families[parent_depth + 1];
    placed.first_id =
        from.first_id + j * s.depths[static_cast<std::size_t>(parent_depth)].id_step + 1;
    place_rounded_family(s, glm::dvec3(from.cx[j], from.cy[j], from.cz[j]),
                         glm::dvec3(from.ax[j], from.ay[j], from.az[j]),
                         s.depths[static_cast<std::size_t>(parent_depth + 1)].distance, placed,
                         rounded);
    return placed;
}

}  // namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS
