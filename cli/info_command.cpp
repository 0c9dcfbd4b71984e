// sphereflake backends / info: what can be rendered, and what it would cost.

#include <cstdio>

#include "backends/registry.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "core/flake.h"
#include "core/memory.h"
#include "core/scene.h"

namespace sphereflake::cli {

int run_backends() {
    for (const BackendInfo& info : backend_registry())
        std::printf("%-16s %s\n", info.key.c_str(), info.description.c_str());
    return kExitOk;
}

int run_info(const std::string& scene, int level) {
    if (level == 0) level = find_scene(scene)->default_level;
    std::printf("scene %s, level %d: %s spheres\n", scene.c_str(), level,
                format_count(flake_sphere_count(level)).c_str());
    const auto available = available_memory_bytes();
    if (available) std::printf("memory available: %s\n", format_bytes(*available).c_str());
    for (const BackendInfo& info : backend_registry()) {
        if (level > info.max_level) {
            std::printf("  %-16s not available above level %d%s%s\n", info.key.c_str(),
                        info.max_level, info.max_level_reason.empty() ? "" : ": deeper than ",
                        info.max_level_reason.c_str());
            continue;
        }
        const std::uint64_t bytes = info.estimate_bytes(level);
        std::printf("  %-16s %12s  %6.1f bytes/sphere%s\n", info.key.c_str(),
                    format_bytes(bytes).c_str(),
                    double(bytes) / double(flake_sphere_count(level)),
                    available && bytes > *available ? "  (does not fit)" : "");
    }
    return kExitOk;
}

}  // namespace sphereflake::cli
