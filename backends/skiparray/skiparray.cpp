#include "backends/skiparray/skiparray.h"

#include "core/flake_bounds.h"
#include "core/sphere_test.h"

namespace sphereflake {

std::uint64_t SkipArray::estimate_bytes(int level) {
    return flake_sphere_count(level) * sizeof(SkipNode);
}

BuildStats SkipArray::build_structure(int level) {
    const FlakeLayout layout(level);
    for (int d = 0; d < level; ++d) {
        const FlakeDepth& depth = layout.depth(d);
        const float bound = depth.height > 1 ? padded_float_bound(subtree_extent(depth)) : 0.0f;
        depths_[static_cast<std::size_t>(d)] =
            SkipDepth{static_cast<float>(depth.radius), bound * bound,
                      static_cast<std::uint32_t>(depth.subtree_size)};
    }
    count_ = layout.sphere_count();
    nodes_.reset(new SkipNode[count_]);  // raw: the generator writes every slot once
    SkipNode* nodes = nodes_.get();
    generate_flake(layout, [&](const FlakeNode& n) {
        nodes[n.index] = SkipNode{glm::vec3(n.center), static_cast<std::uint32_t>(n.depth)};
    });
    return {0, estimate_bytes(level), count_, count_};
}

template <bool AnyHit>
std::uint32_t SkipArray::walk(const FloatRay& ray, float& closest) const {
    std::uint32_t found = kNoSphere;
    const SkipNode* nodes = nodes_.get();
    std::uint64_t i = 0;
    while (i < count_) {
        const SkipNode& node = nodes[i];
        const SkipDepth& depth = depths_[node.depth];
        const SphereProjection p = project_center(ray.origin, ray.direction, node.center);
        // Skip the whole subtree when its bound misses the segment still worth searching.
        if (depth.bound_sq > 0 && !segment_meets_ball(p, depth.bound_sq, ray.tnear, closest)) {
            i += depth.skip;
            continue;
        }
        if (i != ray.ignore_sphere) {
            const float t = sphere_hit(p, depth.radius, ray.tnear, closest);
            if (t < closest) {
                closest = t;
                found = static_cast<std::uint32_t>(i);
                if constexpr (AnyHit) return found;
            }
        }
        ++i;
    }
    return found;
}

void SkipArray::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        hits[k] = Hit{};
        const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
        if (!fray.traceable) continue;
        float closest = fray.tfar;
        const std::uint32_t found = walk<false>(fray, closest);
        if (found == kNoSphere) continue;
        hits[k] = to_double_hit(rays[k], fray, closest, nodes_[found].center,
                                depths_[nodes_[found].depth].radius, found);
    }
}

void SkipArray::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
        float closest = fray.tfar;
        blocked[k] = fray.traceable && walk<true>(fray, closest) != kNoSphere;
    }
}

}  // namespace sphereflake
