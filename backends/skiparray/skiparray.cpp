#include "backends/skiparray/skiparray.h"

#include <algorithm>

#include "backends/skiparray/lanes.h"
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
        const auto radius = static_cast<float>(depth.radius);
        depths_[static_cast<std::size_t>(d)] =
            SkipDepth{.radius = radius,
                      .radius_sq = radius * radius,
                      .bound_sq = bound * bound,
                      .skip = static_cast<std::uint32_t>(depth.subtree_size)};
    }
    count_ = layout.sphere_count();
    nodes_ = LargeArray<SkipNode>(count_);  // uninitialised: the generator writes every slot
    SkipNode* nodes = nodes_.data();
    generate_flake(layout, [&](const FlakeNode& n) {
        nodes[n.index] = SkipNode{glm::vec3(n.center), static_cast<std::uint32_t>(n.depth)};
    });
    return {0, estimate_bytes(level), count_, count_};
}

template <bool AnyHit, bool Count>
void SkipArray::walk_packet(const FloatRay* rays, int n, float* closest_out,
                            std::uint32_t* found, TraversalCounts* counts) const {
    // Lanes without a ray get an empty segment, so they never meet a bound.
    Floats ox{}, oy{}, oz{}, dx{}, dy{}, dz{}, tnear = splat(INFINITY),
                                               closest = splat(-INFINITY);
    unsigned live = 0;
    for (int l = 0; l < n; ++l) {
        found[l] = kNoSphere;
        if (!rays[l].traceable) continue;
        const FloatRay& r = rays[l];
        ox[l] = r.origin.x, oy[l] = r.origin.y, oz[l] = r.origin.z;
        dx[l] = r.direction.x, dy[l] = r.direction.y, dz[l] = r.direction.z;
        tnear[l] = r.tnear, closest[l] = r.tfar;
        live |= 1u << l;
    }
    const SkipNode* const nodes = nodes_.data();
    const std::uint64_t count = live ? count_ : 0;
    std::uint64_t i = 0;
    while (i < count) {
        const SkipNode& node = nodes[i];
        const SkipDepth& depth = depths_[node.depth];
        if constexpr (Count) counts->nodes += static_cast<unsigned>(__builtin_popcount(live));
        // project_center() for every lane, operation for operation.
        const Floats fx = ox - node.center.x, fy = oy - node.center.y, fz = oz - node.center.z;
        const Floats b = -(fx * dx + fy * dy + fz * dz);
        const Floats lx = fx + b * dx, ly = fy + b * dy, lz = fz + b * dz;
        const Floats miss_sq = lx * lx + ly * ly + lz * lz;

        // Skip the subtree when no ray's segment meets its bound. segment_meets_ball()
        // without the square root: entry b - s < closest and exit b + s > tnear.
        if (depth.bound_sq > 0) {
            const Floats disc = depth.bound_sq - miss_sq;
            const Floats to_far = b - closest, to_near = tnear - b;
            const Mask meets = (disc >= 0) & ((to_far < 0) | (to_far * to_far < disc)) &
                               ((to_near < 0) | (to_near * to_near < disc));
            if (!any(meets)) {
                i += depth.skip;
                continue;
            }
        }
        // Lanes whose ray passes within the sphere's radius get the shared scalar test.
        unsigned candidates = mask_bits(depth.radius_sq - miss_sq >= 0) & live;
        while (candidates) {
            const int l = __builtin_ctz(candidates);
            candidates &= candidates - 1;
            const FloatRay& r = rays[l];
            if (i == r.ignore_sphere) continue;
            if constexpr (Count) ++counts->sphere_tests;
            const float t = sphere_hit(project_center(r.origin, r.direction, node.center),
                                       depth.radius, r.tnear, closest[l]);
            if (!(t < closest[l])) continue;
            found[l] = static_cast<std::uint32_t>(i);
            closest_out[l] = t;
            if constexpr (AnyHit) {
                live &= ~(1u << l);  // done: an empty segment from now on
                tnear[l] = INFINITY, closest[l] = -INFINITY;
            } else {
                closest[l] = t;
            }
        }
        if (AnyHit && !live) break;
        ++i;
    }
}

template <bool AnyHit, bool Count, typename Result>
void SkipArray::trace_packets(std::span<const Ray> rays, Result&& result,
                              TraversalCounts* counts) const {
    for (std::size_t k0 = 0; k0 < rays.size(); k0 += kLanes) {
        const int n = static_cast<int>(std::min<std::size_t>(kLanes, rays.size() - k0));
        FloatRay frays[kLanes];
        float closest[kLanes];
        std::uint32_t found[kLanes];
        for (int l = 0; l < n; ++l) frays[l] = to_float_ray(rays[k0 + l], kFlakeSceneBall);
        walk_packet<AnyHit, Count>(frays, n, closest, found, counts);
        for (int l = 0; l < n; ++l) result(k0 + l, frays[l], closest[l], found[l]);
    }
}

void SkipArray::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    trace_packets<false>(
        rays, [&](std::size_t k, const FloatRay& fray, float t, std::uint32_t s) {
            hits[k] = s == kNoSphere ? Hit{}
                                     : to_double_hit(rays[k], fray, t, nodes_[s].center,
                                                     depths_[nodes_[s].depth].radius, s);
        });
}

void SkipArray::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    trace_packets<true>(rays, [&](std::size_t k, const FloatRay&, float, std::uint32_t s) {
        blocked[k] = s != kNoSphere;
    });
}

std::string SkipArray::isa() const {
#if defined(__AVX512F__)
    return "avx512";
#elif defined(__AVX2__)
    return "avx2";
#else
    return "sse2";
#endif
}

std::optional<TraversalCounts> SkipArray::count_traversal(std::span<const Ray> rays,
                                                          bool any_hit) const {
    TraversalCounts counts;
    counts.rays = rays.size();
    const auto ignore = [](std::size_t, const FloatRay&, float, std::uint32_t) {};
    if (any_hit)
        trace_packets<true, true>(rays, ignore, &counts);
    else
        trace_packets<false, true>(rays, ignore, &counts);
    return counts;
}

}  // namespace sphereflake
