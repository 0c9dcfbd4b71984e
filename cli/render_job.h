#pragma once
// What the rendering commands share: the thread count and the memory guard.

#include "core/backend.h"
#include "core/camera.h"
#include "core/scene.h"

namespace sphereflake::cli {

/// Refuses, before anything is allocated, a level whose structure (plus the picture) would
/// not fit in the memory available: a RuntimeFailure that names both numbers.
void check_memory(const BackendInfo& backend, int level, const View& view, const Scene& scene);

/// The worker threads a command really runs: `requested`, capped at the cores the process
/// may use; all of them for 0.
int thread_count(int requested);

/// True when check_memory() would pass.
bool fits_in_memory(const BackendInfo& backend, int level, const View& view,
                    const Scene& scene);

}  // namespace sphereflake::cli
