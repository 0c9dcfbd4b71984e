#include "backends/skiparray-2005/skiparray_2005.h"

#include "core/flake.h"
#include "core/sphere_test_2005.h"

namespace sphereflake {

std::uint64_t SkipArray2005::estimate_bytes(int level) {
    return flake_sphere_count(level) * sizeof(SkipNode2005);
}

BuildStats SkipArray2005::build_structure(const FlakeLayout& layout) {
    count_ = layout.sphere_count();
    // Raw storage, as in 2005: every slot is written exactly once by the generator.
    nodes_.reset(new SkipNode2005[count_]);
    SkipNode2005* nodes = nodes_.get();
    generate_flake(layout, [&](const FlakeNode& n) {
        nodes[n.index] = SkipNode2005{n.center, 2.0 * n.radius, n.center, n.radius,
                                      layout.depth(n.depth).skip_2005};
    });
    return {0, count_ * sizeof(nodes[0]), count_, count_};
}

// The 2005 walk. A bound is skipped when the ray's segment (tnear, closest) misses it. 2005
// wrote this as "bound t >= closest", with t the entry distance or, from inside, the exit
// distance; for its own rays (primary rays from outside every bound, shadow rays with no
// closest hit) the two rules agree to the bit, and for rays that start inside a bound with a
// hit already found this one is correct where the 2005 one is not.
template <bool AnyHit, bool Count>
std::uint32_t SkipArray2005::walk(const Ray& ray, double& closest_out,
                                  TraversalCounts* counts) const {
    // Everything the loop reads lives in locals, so that it stays in registers.
    const glm::dvec3 origin = ray.origin, direction = ray.direction;
    const double tnear = ray.tnear;
    const std::uint64_t ignore = ray.ignore_sphere, count = count_;
    const SkipNode2005* const nodes = nodes_.get();
    double closest = closest_out;
    std::uint32_t found = kNoStoredSphere;
    std::uint64_t i = 0;
    while (i < count) {
        const SkipNode2005& node = nodes[i];
        if constexpr (Count) ++counts->nodes, ++counts->bound_tests;  // its bounding sphere
        const Roots2005 bound =
            sphere_roots_2005(origin, direction, node.bound_center, node.bound_radius);
        if (!bound.valid || bound.t2 < tnear || !(bound.t1 < closest)) {
            i += node.skip;
            continue;
        }
        if constexpr (Count) ++counts->sphere_tests;
        const double t = sphere_hit_2005(
            sphere_roots_2005(origin, direction, node.center, node.radius), tnear);
        if (t < closest && i != ignore) {
            closest = t;
            found = static_cast<std::uint32_t>(i);
            if constexpr (AnyHit) break;
        }
        ++i;
    }
    closest_out = closest;
    return found;
}

void SkipArray2005::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const Ray& ray = rays[k];
        Hit& hit = hits[k];
        hit = Hit{};
        if (!ray_is_traceable(ray)) continue;
        double closest = ray.tfar;
        const std::uint32_t found = walk<false>(ray, closest);
        if (found == kNoStoredSphere) continue;
        hit = hit_2005(ray, closest, nodes_[found].center, nodes_[found].radius, found);
    }
}

void SkipArray2005::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        double closest = rays[k].tfar;
        blocked[k] =
            ray_is_traceable(rays[k]) && walk<true>(rays[k], closest) != kNoStoredSphere;
    }
}

std::optional<TraversalCounts> SkipArray2005::count_traversal(std::span<const Ray> rays,
                                                              bool any_hit) const {
    TraversalCounts counts;
    counts.rays = rays.size();
    for (const Ray& ray : rays) {
        if (!ray_is_traceable(ray)) continue;
        double closest = ray.tfar;
        if (any_hit)
            walk<true, true>(ray, closest, &counts);
        else
            walk<false, true>(ray, closest, &counts);
    }
    return counts;
}

}  // namespace sphereflake
