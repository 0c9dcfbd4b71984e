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
#include "core/scene.h"

namespace sphereflake::cli {

inline constexpr int kMaxImageSide = 65536;

struct RenderOptions {
    std::string scene = "2005";  ///< --scene: a name find_scene() knows
    /// Each 0 until given or taken from the scene's defaults (apply_scene()).
    int level = 0;
    View view{0, 0, 0};
    std::string backend = std::string(kDefaultBackend);
    int threads = 0;     ///< 0: all cores
    std::string output;  ///< -o; empty: flake.png, or heatmap-KIND.png with --heatmap
    std::string stats_path;
    bool quiet = false;
    bool count = false;   ///< --count: the walk's work, from a separate untimed pass
    std::string heatmap;  ///< --heatmap KIND: a cost picture instead of the image
    std::optional<CostKind> heatmap_kind;  ///< parsed from `heatmap`
    std::string heatmap_scale = "linear";  ///< --heatmap-scale linear|log
};

/// Adds --heatmap-scale to `command`, bound to `scale`; it needs `heatmap` (--heatmap).
void add_heatmap_scale_option(CLI::App& command, CLI::Option* heatmap, std::string& scale);

/// A CLI11 check that refuses an empty value: `-o ""` is bad input, not "-o not given".
const CLI::Validator& non_empty();

/// Adds --level to `command`, bound to `level`, accepting 1 to kMaxCountableLevel (each
/// backend then names its own limit); `default_text` is what the help says the default is.
void add_level_option(CLI::App& command, int& level, const std::string& default_text);

/// Adds --scene, a name core/scene.h knows (2005 or balls), bound to `scene`.
void add_scene_option(CLI::App& command, std::string& scene);

/// The scene `o` names, after filling what the command line left at 0 (level, size, spp)
/// with the scene's defaults; throws UsageError for an option the scene does not take
/// (--spp for balls, which traces the pixels' corners).
const Scene& apply_scene(RenderOptions& o);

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

/// "flake-wide, skiparray, ...": the backends that can give `kind` (--heatmap); with
/// kSpheres, those that count anything at all (--count).
std::string counting_backend_keys(CostKind kind);

/// Parses "W" or "WxH" with both sides in 1..kMaxImageSide; throws CLI::ValidationError.
void parse_size(const std::string& text, View& view);

}  // namespace sphereflake::cli
