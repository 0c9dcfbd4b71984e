#pragma once
// The parallel renderer: square tiles on TBB, each traced as one batch of primary rays and
// one batch of shadow rays. Every pixel depends only on its own rays, so the picture is
// bit-identical whatever the thread count or the order the tiles run in.

#include <cstdint>
#include <functional>

#include "core/backend.h"
#include "core/camera.h"
#include "core/image.h"

namespace sphereflake {

struct RenderStats {
    double render_seconds = 0;
    std::uint64_t primary_rays = 0;
    std::uint64_t shadow_rays = 0;

    std::uint64_t rays() const { return primary_rays + shadow_rays; }
    double mrays_per_second() const {
        return render_seconds > 0 ? static_cast<double>(rays()) / render_seconds / 1e6 : 0;
    }
};

/// Called after each tile with the pixels done so far and the total; from any thread.
using RenderProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

struct RenderResult {
    Image image;
    RenderStats stats;
};

/// Renders the default view with `backend`, which must have been built. Runs on the calling
/// thread's TBB arena (limit it with tbb::global_control or a task_arena).
RenderResult render(const Backend& backend, const View& view,
                    const RenderProgress& progress = {});

}  // namespace sphereflake
