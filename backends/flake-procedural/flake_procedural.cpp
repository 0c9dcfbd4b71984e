#include "backends/flake-procedural/flake_procedural.h"

#include <stdexcept>

#include "core/flake_bounds.h"

namespace sphereflake {
namespace {

procedural::ProceduralKernels kernels_for(Isa isa) {
    return pick_variant(isa, &procedural::procedural_kernels_sse2,
                        &procedural::procedural_kernels_avx2,
                        &procedural::procedural_kernels_avx512);
}

}  // namespace

FlakeProcedural::FlakeProcedural(const std::string& options) {
    const WalkOptions parsed = parse_walk_options("flake-procedural", options);
    isa_ = parsed.isa;
    scene_.rule = parsed.rule;
    scene_.in_flight = parsed.in_flight;
    kernels_ = kernels_for(isa_);
}

std::uint64_t FlakeProcedural::estimate_bytes(int /*level*/) {
    return sizeof(procedural::ProceduralScene);
}

BuildStats FlakeProcedural::build_structure(int level) {
    if (level < 1 || level > kMaxProceduralLevel)
        throw std::invalid_argument("flake-procedural takes levels 1 to " +
                                    std::to_string(kMaxProceduralLevel));
    const FlakeLayout layout(level);
    procedural::ProceduralScene& s = scene_;
    s.level = level;
    s.root_axis = flake_root_axis();
    s.ring = detail::ring_tables();
    for (int d = 0; d < level; ++d) {
        const FlakeDepth& depth = layout.depth(d);
        // The same float radius and padded bound as skiparray's and flake-wide's tables.
        const float bound = depth.height > 1 ? padded_float_bound(subtree_extent(depth)) : 0.0f;
        const auto radius = static_cast<float>(depth.radius);
        const double parent_radius = d > 0 ? layout.depth(d - 1).radius : 0.0;
        s.depths[static_cast<std::size_t>(d)] =
            procedural::ProceduralDepth{.distance = parent_radius + depth.radius,
                                        .radius = radius,
                                        .radius_sq = radius * radius,
                                        .bound_sq = bound * bound,
                                        .id_step = depth.subtree_size,
                                        .inverse_radius = 1.0 / static_cast<double>(radius),
                                        .reach = depth.height > 1 ? bound : radius};
    }
    return {0, sizeof(scene_), 0, layout.sphere_count()};  // no array: the tables are all
}

void FlakeProcedural::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    kernels_.intersect(scene_, rays, hits);
}

void FlakeProcedural::occluded(std::span<const Ray> rays,
                               std::span<std::uint8_t> blocked) const {
    kernels_.occluded(scene_, rays, blocked);
}

std::optional<TraversalCounts> FlakeProcedural::count_traversal(std::span<const Ray> rays,
                                                                bool any_hit) const {
    TraversalCounts counts;
    kernels_.count(scene_, rays, any_hit, counts);
    return counts;
}

}  // namespace sphereflake
