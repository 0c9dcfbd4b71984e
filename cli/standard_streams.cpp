#include "cli/standard_streams.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "cli/exit_codes.h"

namespace sphereflake::cli {
namespace {

/// Flushes `stream` (and the C++ stream that writes through it); "" when all its output
/// reached the file, else the reason.
std::string flush_problem(std::FILE* stream, std::ostream& cpp) {
    cpp.flush();
    errno = 0;
    const bool flushed = std::fflush(stream) == 0;
    const int error = errno;
    if (flushed && !std::ferror(stream) && cpp.good()) return "";
    // An earlier write may have failed with nothing left to flush now: its errno is gone.
    return error ? std::strerror(error) : "a write failed";
}

}  // namespace

int with_streams_checked(int code) {
    const std::string out = flush_problem(stdout, std::cout);
    const std::string err = flush_problem(stderr, std::cerr);
    if (out.empty() && err.empty()) return code;
    if (!out.empty() && err.empty())
        std::fprintf(
            stderr,
            "sphereflake: cannot write standard output: %s (the run's exit code was %d)\n",
            out.c_str(), code);
    return kExitRuntime;
}

}  // namespace sphereflake::cli
