#pragma once
// The options shared by the commands, and their checks: each bad value is a UsageError that
// names the flag and what is allowed.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "backends/registry.h"
#include "core/camera.h"
#include "core/cost_map.h"
#include "core/image_compare.h"

namespace sphereflake::cli {

inline constexpr int kMaxImageSide = 65536;

struct RenderOptions {
    int level = 6;
    View view;
    std::string backend = std::string(kDefaultBackend);
    int threads = 0;     ///< 0: all cores
    std::string output;  ///< -o; empty: flake.png, or heatmap-KIND.png with --heatmap
    std::string stats_path;
    bool quiet = false;
    bool count = false;   ///< --count: the walk's work, from a separate untimed pass
    std::string heatmap;  ///< --heatmap KIND: a cost picture instead of the image
    std::optional<CostKind> heatmap_kind;  ///< parsed from `heatmap`
};

/// A CLI11 check that refuses an empty value: `-o ""` is bad input, not "-o not given".
const CLI::Validator& non_empty();

/// Adds --level to `command`, bound to `level`, accepting 1 to kMaxCountableLevel (each
/// backend then names its own limit).
void add_level_option(CLI::App& command, int& level);

/// Adds what every rendering command takes: level, size, spp, threads.
void add_view_options(CLI::App& command, RenderOptions& options);

/// Adds --fail and --fail-percent (idiff's meaning).
void add_tolerance_options(CLI::App& command, Tolerance& tolerance);

/// Adds the render options (level, size, spp, backend, threads, -o, --stats, --quiet,
/// --count, --heatmap).
void add_render_options(CLI::App& command, RenderOptions& options);

/// Checks what CLI11 cannot check alone (the backend's level limit, --heatmap, -o); throws
/// UsageError. The view options need nothing more: their callbacks read and check them.
void finish_render_options(RenderOptions& options);

/// True for a name ending in .png (either case).
bool ends_with_png(const std::string& path);

/// "flake-wide, skiparray, ...": the backends that count their walk (--count, --heatmap).
std::string counting_backend_keys();

/// Parses "W" or "WxH" with both sides in 1..kMaxImageSide; throws CLI::ValidationError.
void parse_size(const std::string& text, View& view);

}  // namespace sphereflake::cli
