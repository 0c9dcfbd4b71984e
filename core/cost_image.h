#pragma once
// Cost pictures (core/cost_map.h) as files: a titled false-colour PNG with its colour scale,
// several of them side by side in one PNG, and the raw values as a float EXR. Each writes to
// the path it is given (a temporary of the checked output path) and throws ImageFileError
// when that fails.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/cost_map.h"

namespace sphereflake {

/// The colour scale of one or several pictures: black at 0, yellow at `top` and above,
/// linear in the value or in log10(1 + value) (which keeps a layout that does little work
/// from going black beside one that does a lot).
struct CostScale {
    float top = 0;
    bool log = false;
    /// "nodes per pixel, linear, 0 to 147" (the legend's last line).
    std::string describe(const CostMap& map) const;
};

/// One picture of a mosaic: a map and the title above it (the backend, say).
struct CostPanel {
    const CostMap* map;
    std::string title;
};

/// "inferno" false colour of the map on `scale`, `title` in a band above it and the scale
/// below: the colour ramp with ticks at round values, their numbers, and describe()'s line.
void write_cost_png(const CostPanel& panel, const CostScale& scale, const std::string& path);

/// The panels side by side, 8 pixels apart, all on `scale`. They must share a height.
void write_cost_mosaic(std::span<const CostPanel> panels, const CostScale& scale,
                       const std::string& path);

/// The size of the picture write_cost_png() makes of `map` (and of each mosaic panel).
int cost_png_height(const CostMap& map);
int cost_mosaic_width(std::span<const CostPanel> panels);

/// The raw values, one float channel "Y", the unit in the "ImageDescription" metadata.
void write_cost_exr(const CostMap& map, const std::string& path);

/// "linear" or "log"; nullopt for anything else.
std::optional<bool> parse_cost_scale(std::string_view text);
inline constexpr const char* kCostScales = "linear, log";

}  // namespace sphereflake
