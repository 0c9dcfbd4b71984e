#include "core/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <vector>

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/shading.h"
#include "core/worker_threads.h"

namespace sphereflake {
namespace {

// 16 x 16 pixels: with 4 samples a batch of 1,024 rays, big enough to amortise the virtual
// call and small enough to balance the load of two cores.
constexpr int kTileSize = 16;

/// Traces one tile: its primary rays, then the shadow rays of the lit hits, then each
/// pixel's mean, the samples summed in their fixed order.
struct TileTracer {
    const Backend* backend;
    const Camera* camera;
    glm::dvec3 light;
    const View* view;
    Image* image;

    std::vector<Ray> primary, shadow;
    std::vector<Hit> hits;
    std::vector<double> shade;
    std::vector<std::size_t> shadow_sample;
    std::vector<std::uint8_t> blocked;
    std::uint64_t eye_hits = 0;  ///< primary rays that met a sphere, over this thread's tiles

    std::uint64_t trace(int row0, int row1, int col0, int col1) {
        const int spp = view->spp;
        // Written in place: push_back's capacity check per ray measured in the profile.
        primary.resize(static_cast<std::size_t>(row1 - row0) * (col1 - col0) * spp);
        Ray* ray = primary.data();
        for (int i = row0; i < row1; ++i, ray += static_cast<std::ptrdiff_t>(col1 - col0) * spp)
            camera->primary_rays(i, col0, col1, ray);
        hits.resize(primary.size());
        backend->intersect(primary, hits);

        // Diffuse term of every sample; lit ones get a shadow ray.
        const ShadowRule rule = backend->shadow_rule();
        shade.assign(primary.size(), 0.0);
        shadow.clear();
        shadow_sample.clear();
        for (std::size_t k = 0; k < primary.size(); ++k) {
            if (!hits[k].hit()) continue;
            ++eye_hits;
            const double d = diffuse(hits[k], light);
            if (d <= 0.0) continue;
            shade[k] = d;
            shadow.push_back(shadow_ray(primary[k], hits[k], rule, light));
            shadow_sample.push_back(k);
        }
        blocked.resize(shadow.size());
        backend->occluded(shadow, blocked);
        for (std::size_t m = 0; m < shadow.size(); ++m)
            if (blocked[m]) shade[shadow_sample[m]] = 0.0;

        std::size_t k = 0;
        for (int i = row0; i < row1; ++i)
            for (int j = col0; j < col1; ++j) {
                double sum = 0;
                for (int s = 0; s < spp; ++s) sum += shade[k++];
                image->mean[static_cast<std::size_t>(i) * view->width + j] = sum / spp;
            }
        return shadow.size();
    }
};

}  // namespace

RenderResult render(const Backend& backend, const View& view, const RenderProgress& progress) {
    RenderResult result{Image(view.width, view.height), {}};
    const Camera camera(view);
    const std::uint64_t total = static_cast<std::uint64_t>(view.width) * view.height;
    std::atomic<std::uint64_t> shadow_rays{0}, pixels_done{0};

    // One tracer per thread, its buffers reused from tile to tile: fresh ones for every tile
    // cost a page fault per buffer page, measurable next to the walk itself.
    tbb::enumerable_thread_specific<TileTracer> tracers(TileTracer{
        &backend, &camera, light_direction(), &view, &result.image, {}, {}, {}, {}, {}, {}, 0});

    start_worker_threads([&] { tracers.local(); });
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, view.height, kTileSize, 0, view.width, kTileSize),
        [&](const tbb::blocked_range2d<int>& tile) {
            TileTracer& tracer = tracers.local();
            shadow_rays += tracer.trace(tile.rows().begin(), tile.rows().end(),
                                        tile.cols().begin(), tile.cols().end());
            const std::uint64_t pixels =
                static_cast<std::uint64_t>(tile.rows().size()) * tile.cols().size();
            const std::uint64_t done = pixels_done += pixels;
            if (progress) progress(done, total);
        });
    result.stats.render_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stats.primary_rays = total * static_cast<std::uint64_t>(view.spp);
    result.stats.shadow_rays = shadow_rays;
    // SPD's table for this one-generation tracer: eye rays, those that hit, their shadow rays.
    RayCounts& counts = result.stats.counts;
    counts.traced[1] = result.stats.primary_rays;
    for (const TileTracer& tracer : tracers) counts.hits[1] += tracer.eye_hits;
    counts.shadow[1] = shadow_rays;
    return result;
}

}  // namespace sphereflake
