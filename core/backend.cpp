#include "core/backend.h"

#include <chrono>

namespace sphereflake {

void Backend::build(int level) {
    const auto start = std::chrono::steady_clock::now();
    BuildStats stats = build_structure(level);
    stats.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats_ = stats;
}

}  // namespace sphereflake
