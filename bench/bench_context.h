#pragma once
// What a benchmark run records about itself, so that its JSON alone says where its numbers
// come from: the suite's flags of its own, the run's context, and the warm-up before timing.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sphereflake::bench {

/// The value of "--image=N" (side of the primary view), strictly parsed: digits only,
/// 8 to 8192; nullopt for anything else.
std::optional<int> parse_image_side(std::string_view value);

inline constexpr int kMinImage = 8, kMaxImage = 8192;

/// Adds to Google Benchmark's context (and so to its JSON): commit, build type, compiler,
/// Embree version, image side, primary and random ray counts, all-core thread count, and the
/// instruction set each of `specs` (backend keys with options) runs ("isa:<spec>").
void add_run_context(int image_side, const std::vector<std::string>& specs);

/// Builds a small flake with every backend and traces a few rays on all threads, so that
/// starting TBB's workers, Embree's device and the allocator are not timed in the first
/// benchmark of the run.
void warm_up();

}  // namespace sphereflake::bench
