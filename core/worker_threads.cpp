#include "core/worker_threads.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include <emmintrin.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace sphereflake {

void start_worker_threads(const std::function<void()>& on_each_thread) {
    const int threads = static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()),
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    if (threads <= 1) {
        if (on_each_thread) on_each_thread();
        return;
    }
    // One task a thread, each held until all have begun: no thread can take two, so every
    // one of them has to wake. The deadline bounds the wait where fewer are available.
    std::atomic<int> arrived{0};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    tbb::parallel_for(
        0, threads, 1,
        [&](int) {
            if (on_each_thread) on_each_thread();
            arrived.fetch_add(1);
            while (arrived.load() < threads && std::chrono::steady_clock::now() < deadline)
                _mm_pause();
        },
        tbb::simple_partitioner{});
}

}  // namespace sphereflake
