#pragma once
// What the wide flake layouts' walks read of their walk= and flight= options (parsed with
// the other layout options in layout_options.cpp), and the dispatch of a walk over the
// number of rays kept in flight.

#include <type_traits>

namespace sphereflake {

/// How a batch is walked: one ray at a time, packets of rays, or chosen per group of rays
/// (packets for coherent groups, backends/common/ray_coherence.h).
enum class WalkRule { kAuto, kSingle, kPacket };

/// Calls walk(std::integral_constant<int, N>{}) with N = in_flight (1, 2, 4 or 8; 4 for
/// anything else), so that each walk is compiled with its count as a constant.
template <typename Walk>
void with_in_flight(int in_flight, Walk&& walk) {
    switch (in_flight) {
        case 1:
            return walk(std::integral_constant<int, 1>{});
        case 2:
            return walk(std::integral_constant<int, 2>{});
        case 8:
            return walk(std::integral_constant<int, 8>{});
        default:
            return walk(std::integral_constant<int, 4>{});
    }
}

}  // namespace sphereflake
