#include "core/backend.h"

#include <chrono>
#include <string>

#include "core/flake.h"

namespace sphereflake {

void Backend::build(int level, Placement placement) {
    const auto start = std::chrono::steady_clock::now();
    BuildStats stats = build_structure(FlakeLayout(level, placement));
    stats.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats_ = stats;
}

std::string level_error(const BackendInfo& info, std::string_view spec, int level) {
    if (level <= info.max_level) return "";
    if (!info.max_level_reason.empty())
        return "level " + std::to_string(level) + " is deeper than " + info.max_level_reason +
               " (deepest: " + std::to_string(info.max_level) + ")";
    return "backend '" + std::string(spec) + "' takes levels 1 to " +
           std::to_string(info.max_level) + ", got " + std::to_string(level);
}

}  // namespace sphereflake
