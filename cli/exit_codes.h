#pragma once
// The command line's exit codes, one meaning each.

#include <stdexcept>

namespace sphereflake::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitDifferent = 1;  ///< a comparison found images outside tolerance
inline constexpr int kExitUsage = 2;      ///< bad usage or input: nothing was written
inline constexpr int kExitRuntime = 3;    ///< I/O or memory failure at run time

/// Bad usage or input, reported as one line and exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A failure at run time (I/O, memory), reported as one line and exit code 3.
struct RuntimeFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace sphereflake::cli
