#pragma once
// Cost pictures (core/cost_map.h) as files: a false-colour PNG with its colour scale, and the
// raw values as a float EXR. Each writes to the path it is given (a temporary of the checked
// output path) and throws ImageFileError when that fails.

#include <string>

#include "core/cost_map.h"

namespace sphereflake {

/// "inferno" false colour of value / scale_max (black 0, yellow scale_max and above), with a
/// band below the picture: the colour ramp from 0 to scale_max, labelled with both ends and
/// the unit. Several maps written with one scale_max can be set side by side.
void write_cost_png(const CostMap& map, float scale_max, const std::string& path);

/// The height of the picture write_cost_png() makes: the map's, plus the band of its scale.
int cost_png_height(const CostMap& map);

/// The raw values, one float channel "Y", the unit in the "ImageDescription" metadata.
void write_cost_exr(const CostMap& map, const std::string& path);

}  // namespace sphereflake
