#include "backends/flake-wide/flake_wide.h"

#include "core/flake_bounds.h"

namespace sphereflake {
namespace {

std::uint64_t family_count(int level) {
    return level > 1 ? flake_sphere_count(level - 1) : 0;  // one per inner node
}

}  // namespace

std::uint64_t FlakeWide::estimate_bytes(int level) {
    return family_count(level) * sizeof(wide::Family);
}

BuildStats FlakeWide::build_structure(const FlakeLayout& layout) {
    const int level = layout.level();
    wide::WideScene& s = scene_;
    s.level = level;
    for (int d = 0; d < level; ++d) {
        const FlakeDepth& depth = layout.depth(d);
        const float bound = depth.height > 1 ? padded_float_bound(subtree_extent(depth)) : 0.0f;
        const auto radius = static_cast<float>(depth.radius);
        s.depths[static_cast<std::size_t>(d)] =
            wide::WideDepth{.radius = radius,
                            .radius_sq = radius * radius,
                            .bound_sq = bound * bound,
                            .id_step = static_cast<std::uint32_t>(depth.subtree_size),
                            .inverse_radius = 1.0 / static_cast<double>(radius),
                            .reach = depth.height > 1 ? bound : radius};
    }
    s.family_count = family_count(level);
    // Uninitialised, pre-faulted pages (core/large_array.h): the generator writes every lane.
    families_ = LargeArray<wide::Family>(s.family_count);
    wide::Family* families = families_.data();
    s.root_center = glm::vec3(0.0f);  // the generator's root sits at the origin
    kernels_.build(layout, families);
    s.families = families;
    return {0, families_.bytes(), s.family_count, layout.sphere_count()};
}

}  // namespace sphereflake
