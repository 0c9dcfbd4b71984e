#include "backends/skiparray/skiparray.h"

#include "core/flake_bounds.h"

namespace sphereflake {

std::uint64_t SkipArray::estimate_bytes(int level) {
    return flake_sphere_count(level) * sizeof(SkipNode);
}

BuildStats SkipArray::build_structure(const FlakeLayout& layout) {
    const int level = layout.level();
    for (int d = 0; d < level; ++d) {
        const FlakeDepth& depth = layout.depth(d);
        const float bound = depth.height > 1 ? padded_float_bound(subtree_extent(depth)) : 0.0f;
        const auto radius = static_cast<float>(depth.radius);
        scene_.depths[static_cast<std::size_t>(d)] =
            SkipDepth{.radius = radius,
                      .radius_sq = radius * radius,
                      .bound_sq = bound * bound,
                      .skip = static_cast<std::uint32_t>(depth.subtree_size)};
    }
    const std::uint64_t count = layout.sphere_count();
    nodes_ = LargeArray<SkipNode>(count);  // uninitialised: the generator writes every slot
    SkipNode* nodes = nodes_.data();
    kernels_.build(layout, nodes);
    scene_.nodes = nodes;
    scene_.count = count;
    return {0, nodes_.bytes(), count, count};
}

}  // namespace sphereflake
