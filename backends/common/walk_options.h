#pragma once
// The options every wide flake layout takes (isa=, walk=, flight=), parsed in one place, and
// the dispatch of a walk over the number of rays kept in flight.

#include <string>
#include <type_traits>

#include "backends/common/isa.h"

namespace sphereflake {

/// How a batch is walked: one ray at a time, packets of rays, or chosen per group of rays
/// (packets for coherent groups, backends/common/ray_coherence.h).
enum class WalkRule { kAuto, kSingle, kPacket };

struct WalkOptions {
    Isa isa = best_isa();
    WalkRule rule = WalkRule::kAuto;
    int in_flight = 4;  ///< single rays stepped in turn: 1, 2, 4 or 8
};

/// Parses "isa=sse2|avx2|avx512", "walk=auto|single|packet" and "flight=1|2|4|8", comma
/// separated; throws std::invalid_argument naming `backend` and what is allowed.
WalkOptions parse_walk_options(const std::string& backend, const std::string& options);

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
