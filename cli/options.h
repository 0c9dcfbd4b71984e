#pragma once
// The options shared by the commands, and their checks: each bad value is a UsageError that
// names the flag and what is allowed.

#include <string>

#include <CLI/CLI.hpp>

#include "backends/registry.h"
#include "core/camera.h"
#include "core/image_compare.h"

namespace sphereflake::cli {

inline constexpr int kMaxImageSide = 65536;

struct RenderOptions {
    int level = 6;
    std::string size = "1024";
    View view;
    std::string backend = std::string(kDefaultBackend);
    int threads = 0;  ///< 0: all cores
    std::string output = "flake.png";
    std::string stats_path;
    bool quiet = false;
};

/// Adds --level to `command`, bound to `level`, accepting 1 to kMaxFlakeLevel.
void add_level_option(CLI::App& command, int& level);

/// Adds what every rendering command takes: level, size, spp, threads.
void add_view_options(CLI::App& command, RenderOptions& options);

/// Adds --fail and --fail-percent (idiff's meaning).
void add_tolerance_options(CLI::App& command, Tolerance& tolerance);

/// Adds the render options (level, size, spp, backend, threads, -o, --stats, --quiet).
void add_render_options(CLI::App& command, RenderOptions& options);

/// Checks what CLI11 cannot check alone and fills `options.view`; throws UsageError.
void finish_render_options(RenderOptions& options);

/// Parses "W" or "WxH" with both sides in 1..kMaxImageSide; throws UsageError.
void parse_size(const std::string& text, View& view);

}  // namespace sphereflake::cli
