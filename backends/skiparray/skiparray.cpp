#include "backends/skiparray/skiparray.h"

#include <stdexcept>

#include "core/backend_options.h"
#include "core/flake_bounds.h"

namespace sphereflake {
namespace {

skip::SkipKernels kernels_for(Isa isa) {
    return pick_variant(isa, &skip::skip_kernels_sse2, &skip::skip_kernels_avx2,
                        &skip::skip_kernels_avx512);
}

}  // namespace

SkipArray::SkipArray(const std::string& options) : isa_(best_isa()) {
    constexpr const char* kAllowed = "allowed: isa=sse2|avx2|avx512";
    for (const BackendOption& option : split_backend_options("skiparray", options, kAllowed)) {
        if (option.name != "isa" || !option.has_value)
            throw std::invalid_argument("skiparray: unknown option '" + option.word + "'; " +
                                        kAllowed);
        isa_ = parse_isa(option.value);
    }
    kernels_ = kernels_for(isa_);
}

std::uint64_t SkipArray::estimate_bytes(int level) {
    return flake_sphere_count(level) * sizeof(SkipNode);
}

BuildStats SkipArray::build_structure(int level) {
    const FlakeLayout layout(level);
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

void SkipArray::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    kernels_.intersect(scene_, rays, hits);
}

void SkipArray::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    kernels_.occluded(scene_, rays, blocked);
}

std::optional<TraversalCounts> SkipArray::count_traversal(std::span<const Ray> rays,
                                                          bool any_hit) const {
    TraversalCounts counts;
    kernels_.count(scene_, rays, any_hit, counts);
    return counts;
}

}  // namespace sphereflake
