// stop_idle_blas_threads(): with OpenBLAS loaded (Debian's OpenImageIO brings it in through
// OpenCV) its worker threads are gone afterwards; with no OpenBLAS it changes nothing.

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "core/blas_threads.h"

namespace sphereflake {
namespace {

std::size_t thread_count() {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry :
         std::filesystem::directory_iterator("/proc/self/task"))
        ++n;
    return n;
}

TEST(BlasThreads, StopsOpenBlasWorkersAndNothingElse) {
    const bool openblas = dlsym(RTLD_DEFAULT, "blas_thread_shutdown_") != nullptr;
    const std::size_t before = thread_count();
    stop_idle_blas_threads();
    const std::size_t after = thread_count();
    if (!openblas || std::thread::hardware_concurrency() < 2) {
        EXPECT_EQ(after, before);
        return;
    }
    // OpenBLAS starts one worker per core beyond the first when the process loads it (ctest
    // runs each test in a process of its own); a second call finds nothing left to stop.
    if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) {
        EXPECT_LT(after, before);
    }
    stop_idle_blas_threads();
    EXPECT_EQ(thread_count(), after);
}

}  // namespace
}  // namespace sphereflake
