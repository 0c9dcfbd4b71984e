#pragma once
// The two rules that place a node's 9 children: the 2005 program's rings and SPD's fixed
// directions (docs/scene.md, "Placement"). Every layout that stores or places spheres takes
// one, and a scene names its own (core/scene.h).

#include <cstdint>
#include <string_view>

namespace sphereflake {

enum class Placement : std::uint8_t {
    /// SCENE.md: a ring of 6 below and 3 above the node's equator, about its axis; root
    /// radius 1, axis normalize(0.25, 1, -0.5).
    k2005,
    /// SPD-BALLS.md: 9 fixed directions turned by the shortest rotation taking +Z to the
    /// node's axis; root radius 0.5, axis +Z.
    kSpd,
};

/// "2005" or "spd".
constexpr std::string_view to_string(Placement p) {
    return p == Placement::kSpd ? "spd" : "2005";
}

}  // namespace sphereflake
