#pragma once
// How much memory this process may still take, for the render command's guard.

#include <cstdint>
#include <optional>

namespace sphereflake {

/// MemAvailable from /proc/meminfo, lowered to the cgroup's remaining limit where one is
/// set; nullopt where neither can be read.
std::optional<std::uint64_t> available_memory_bytes();

/// The process's peak resident memory so far (getrusage's ru_maxrss), in bytes.
std::uint64_t peak_resident_bytes();

}  // namespace sphereflake
