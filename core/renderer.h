#pragma once
// The parallel renderer: square tiles on TBB, each traced as one batch of primary rays and
// one batch of shadow rays. Every pixel depends only on its own rays, so the picture is
// bit-identical whatever the thread count or the order the tiles run in.

#include <array>
#include <cstdint>
#include <functional>

#include "core/backend.h"
#include "core/camera.h"
#include "core/image.h"

namespace sphereflake {

/// Rays by kind as SPD's table counts them (docs/scene.md, "Ray counts"), per depth: the
/// eye rays are depth 1, a reflection of a depth-d hit is depth d + 1, and a shadow ray is
/// counted at the depth of the hit it leaves (generated, blocked or not).
struct RayCounts {
    static constexpr int kMaxDepth = 8;
    std::array<std::uint64_t, kMaxDepth + 1> traced{};  ///< rays traced at depth d
    std::array<std::uint64_t, kMaxDepth + 1> hits{};    ///< of them, meeting a surface
    std::array<std::uint64_t, kMaxDepth + 1> shadow{};  ///< shadow rays from depth-d hits

    std::uint64_t eye() const { return traced[1]; }
    std::uint64_t eye_hits() const { return hits[1]; }
    std::uint64_t reflected() const {
        std::uint64_t n = 0;
        for (std::size_t d = 2; d < traced.size(); ++d) n += traced[d];
        return n;
    }
    std::uint64_t shadow_total() const {
        std::uint64_t n = 0;
        for (const std::uint64_t s : shadow) n += s;
        return n;
    }
    RayCounts& operator+=(const RayCounts& o) {
        for (std::size_t d = 0; d < traced.size(); ++d)
            traced[d] += o.traced[d], hits[d] += o.hits[d], shadow[d] += o.shadow[d];
        return *this;
    }
};

/// Where a corner-ray render's time went, in seconds summed over the threads that traced
/// tiles: the backend's batches by kind, and the rest of the tiles' work (camera rays, shading,
/// making the next rays, adding up the lights), which is the renderer's and the same code for
/// every backend. Measured per batch with the time-stamp counter; zero for the 2005 tracer.
struct PhaseSeconds {
    double eye = 0;                  ///< intersect() of the eye rays
    double reflected = 0;            ///< intersect() of the reflection rays, every depth
    double shadow_from_spheres = 0;  ///< occluded() of shadow rays leaving spheres
    double shadow_from_floor = 0;    ///< occluded() of shadow rays leaving the floor
    double renderer = 0;             ///< the rest of the tiles' time

    double total() const {
        return eye + reflected + shadow_from_spheres + shadow_from_floor + renderer;
    }
};

struct RenderStats {
    double render_seconds = 0;
    PhaseSeconds phases;
    std::uint64_t primary_rays = 0;
    std::uint64_t shadow_rays = 0;
    std::uint64_t reflected_rays = 0;
    RayCounts counts;  ///< by depth (the 2005 tracer has depth 1 only)

    std::uint64_t rays() const { return primary_rays + shadow_rays + reflected_rays; }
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
