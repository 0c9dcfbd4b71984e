// stop_idle_blas_threads(): with OpenBLAS loaded (Debian's OpenImageIO, in the image module,
// brings it in through OpenCV) its worker threads are gone afterwards; with no OpenBLAS it
// changes nothing.

#include <dlfcn.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "core/blas_threads.h"
#include "core/image_codec.h"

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
    // Nothing of a BLAS is in the program itself (OpenImageIO is in the image module), so
    // here the call finds nothing to stop.
    const std::size_t before = thread_count();
    stop_idle_blas_threads();
    EXPECT_EQ(thread_count(), before);
}

// Loading the image module loads OpenBLAS (OpenImageIO, OpenCV) and with it one worker per
// core beyond the first, which busy-waits (sched_yield) for a while; the loader stops it. So
// the process, idle for 0.3 s after the load, uses almost no CPU: measured 0.000 s, and
// 0.059 s with the worker left to spin. ctest runs each test in a process of its own: this one
// loads here.
TEST(BlasThreads, LoadingTheImageModuleLeavesNoThreadSpinning) {
    ASSERT_FALSE(image_codec_loaded());
    image_codec();
    ASSERT_TRUE(image_codec_loaded());
    const auto cpu_seconds = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
               1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    };
    const double before = cpu_seconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_LT(cpu_seconds() - before, 0.02);
}

}  // namespace
}  // namespace sphereflake
