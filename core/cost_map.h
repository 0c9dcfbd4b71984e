#pragma once
// What each pixel of the default view costs a backend, for cost pictures (`render
// --heatmap`), the way Embree's tutorials show `--shader cycles`: time for every backend,
// Embree's included; traversal work for the layouts that count their walk.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/backend.h"
#include "core/camera.h"

namespace sphereflake {

enum class CostKind {
    kCycles,   ///< time-stamp-counter cycles to trace the pixel's primary and shadow rays
    kNodes,    ///< nodes (or families) visited by them
    kTests,    ///< bound tests and sphere tests made for them
    kSpheres,  ///< sphere tests alone: the one counter embree-user's callbacks give too
};

/// "cycles", "nodes", "tests", "spheres"; nullopt for anything else.
std::optional<CostKind> parse_cost_kind(std::string_view text);
const char* to_string(CostKind kind);
inline constexpr const char* kCostKinds = "cycles, nodes, tests, spheres";

/// One value per pixel, row-major, first row at the top.
struct CostMap {
    int width = 0, height = 0;
    CostKind kind = CostKind::kCycles;
    std::vector<float> value;

    float max() const;
    double mean() const;
    /// The top of a picture's colour scale: the maximum for work; for cycles the 99.5th
    /// percentile, since a pixel whose thread was preempted costs a thousand others.
    float scale_top() const;
    /// "TSC cycles per pixel", "nodes per pixel", "tests per pixel", "sphere tests per pixel".
    std::string unit() const;
};

/// True when `backend` can give `kind`: cycles always; sphere tests where it counts them
/// (embree-user too); nodes and tests where it counts its whole walk.
bool backend_has_cost(const Backend& backend, CostKind kind);

/// Traces the default view pixel by pixel (its samples as one batch, then their shadow rays
/// as another, the way the renderer traces a tile) and records each pixel's cost. Pixels run
/// in parallel on the caller's TBB arena. For cycles the batches are 1/256 of the renderer's,
/// so absolute values include per-batch overhead that a render amortises; compare pixels and
/// backends, not totals. Throws std::invalid_argument when the backend has no such cost.
CostMap cost_map(const Backend& backend, const View& view, CostKind kind);

/// The work of the whole default view, traced as the renderer traces it (tiles of 16 x 16
/// pixels: their primary rays as one batch, the shadow rays of the lit hits as another),
/// by the backend's counting walk (`render --count`); nullopt where it does not count.
std::optional<TraversalCounts> count_view(const Backend& backend, const View& view);

}  // namespace sphereflake
