#include "cli/render_job.h"

#include <tbb/info.h>

#include "cli/exit_codes.h"
#include "cli/format.h"
#include "core/memory.h"

namespace sphereflake::cli {
namespace {

std::uint64_t bytes_needed(const BackendInfo& backend, int level, const View& view,
                           const Scene& scene) {
    const std::uint64_t pixels = std::uint64_t(view.width) * std::uint64_t(view.height);
    // The double means, plus the 8-bit or float copy made for the file, per channel; a
    // corner-traced scene also keeps its corners' colours (3 doubles each).
    const std::uint64_t channels = scene.corner_rays ? 3 : 1;
    const std::uint64_t corners =
        scene.corner_rays ? std::uint64_t(view.width + 1) * std::uint64_t(view.height + 1) : 0;
    return backend.estimate_bytes(level) + pixels * channels * (8 + 4) + corners * 24;
}

}  // namespace

int thread_count(int requested) {
    // TBB never runs more threads than the process may use (tbb::global_control only caps
    // it), so a larger request runs on all cores and is reported as what ran.
    const int available = tbb::info::default_concurrency();
    return requested > 0 && requested < available ? requested : available;
}

bool fits_in_memory(const BackendInfo& backend, int level, const View& view,
                    const Scene& scene) {
    const auto available = available_memory_bytes();
    return !available || bytes_needed(backend, level, view, scene) <= *available;
}

void check_memory(const BackendInfo& backend, int level, const View& view, const Scene& scene) {
    const auto available = available_memory_bytes();
    const std::uint64_t needed = bytes_needed(backend, level, view, scene);
    if (available && needed > *available)
        throw RuntimeFailure("level " + std::to_string(level) + " with backend '" +
                             backend.key + "' at " + std::to_string(view.width) + "x" +
                             std::to_string(view.height) + " needs about " +
                             format_bytes(needed) + " but only " + format_bytes(*available) +
                             " of memory is available");
}

}  // namespace sphereflake::cli
