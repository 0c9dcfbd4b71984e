#include "backends/flake-procedural/flake_procedural.h"

#include <stdexcept>

#include "core/flake_bounds.h"

namespace sphereflake {

std::uint64_t FlakeProcedural::estimate_bytes(int /*level*/) {
    return sizeof(procedural::ProceduralScene);
}

BuildStats FlakeProcedural::build_structure(const FlakeLayout& layout) {
    const int level = layout.level();
    if (level < 1 || level > kMaxProceduralLevel)
        throw std::invalid_argument("flake-procedural takes levels 1 to " +
                                    std::to_string(kMaxProceduralLevel));
    procedural::ProceduralScene& s = scene_;
    s.level = level;
    s.root_axis = layout.root_axis();
    s.placement = detail::placement_tables(layout.placement());
    for (int d = 0; d < level; ++d) {
        const FlakeDepth& depth = layout.depth(d);
        // The same float radius and padded bound as skiparray's and flake-wide's tables.
        const float bound = depth.height > 1 ? padded_float_bound(subtree_extent(depth)) : 0.0f;
        const auto radius = static_cast<float>(depth.radius);
        s.depths[static_cast<std::size_t>(d)] =
            procedural::ProceduralDepth{.distance = depth.distance,
                                        .radius = radius,
                                        .radius_sq = radius * radius,
                                        .bound_sq = bound * bound,
                                        .id_step = depth.subtree_size,
                                        .inverse_radius = 1.0 / static_cast<double>(radius),
                                        .reach = depth.height > 1 ? bound : radius};
    }
    return {0, sizeof(scene_), 0, layout.sphere_count()};  // no array: the tables are all
}

}  // namespace sphereflake
