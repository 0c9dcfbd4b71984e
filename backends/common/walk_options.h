#pragma once
// What the wide flake layouts' walks read of their walk= option (parsed with the other
// layout options in layout_options.cpp).

namespace sphereflake {

/// How a batch is walked: one ray at a time, packets of rays, or chosen per group of rays
/// (packets for coherent groups, backends/common/ray_coherence.h).
enum class WalkRule { kAuto, kSingle, kPacket };

}  // namespace sphereflake
