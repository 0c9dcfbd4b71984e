#pragma once
// TBB starts its worker threads on a process's first parallel loop, and they sleep when idle.
// A render's clock should count rendering, not that: measured here (2 threads, level-5 balls
// render), the second thread entered a flake-wide render 0.8-1.8 ms after the clock started,
// where both entered an embree-user render within 0.05 ms (Embree's build had woken them).

#include <functional>

namespace sphereflake {

/// Returns once every thread the current arena may use (at most tbb::global_control's
/// max_allowed_parallelism) is running a task, or after 20 ms if some never come. Each of
/// those threads calls `on_each_thread` first, once: a render makes its per-thread buffers
/// there, before its clock starts, as it does its picture's.
void start_worker_threads(const std::function<void()>& on_each_thread = {});

}  // namespace sphereflake
