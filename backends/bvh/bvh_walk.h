#pragma once
// What the bvh walks share, compiled with each of them once per ISA (include only from
// bvh2_walk.cpp and bvh_wide_walk.cpp): the ray set-up for slab tests, the leaf test with the
// lowest-id tie rule, and a layout's one-ray walk as the walk the batch queries take.

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <span>

#include <glm/vec3.hpp>

#include "backends/bvh/bvh_kernels.h"
#include "backends/common/group_queries.h"
#include "backends/common/simd_lanes.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"

// Per-ISA entry point names: SPHEREFLAKE_KERNELS (bvh_kernels_<isa>) and the layout.
#define SPHEREFLAKE_BVH_CAT2(a, b) a##b
#define SPHEREFLAKE_BVH_CAT(a, b) SPHEREFLAKE_BVH_CAT2(a, b)
#define SPHEREFLAKE_BVH_ENTRY(layout) SPHEREFLAKE_BVH_CAT(SPHEREFLAKE_KERNELS, _##layout)

namespace sphereflake::bvh::SPHEREFLAKE_ISA_NS {

// The shared lanes of this variant (simd_lanes.h), by their plain names.
using namespace ::sphereflake::SPHEREFLAKE_ISA_NS;

/// The closest hit so far: distance, sphere id (for the tie rule) and leaf slot.
struct Closest {
    float t;
    std::uint32_t sphere = kNoStoredSphere;
    std::uint32_t slot = 0;
};

/// A float ray made ready for slab tests: reciprocal direction and, per axis, 1 where the
/// ray runs towards lower coordinates (its near plane is the box's upper one). The sign is
/// taken from the reciprocal so that a direction of -0 (reciprocal -inf) picks correctly.
struct SlabRay {
    glm::vec3 origin;
    glm::vec3 inv;
    std::array<int, 3> sign;
};

inline SlabRay slab_ray(const FloatRay& r) {
    const glm::vec3 inv(1.0f / r.direction.x, 1.0f / r.direction.y, 1.0f / r.direction.z);
    return {r.origin, inv, {inv.x < 0, inv.y < 0, inv.z < 0}};
}

/// std::nextafter(x, +inf) without the library call (x is never NaN here; +inf stays).
inline float next_up(float x) {
    if (!(x < INFINITY)) return x;
    if (x == 0.0f) return std::numeric_limits<float>::denorm_min();
    const auto bits = std::bit_cast<std::uint32_t>(x);
    return std::bit_cast<float>(x > 0.0f ? bits + 1 : bits - 1);
}

/// Tests the spheres of one leaf. Closest hit: keeps the nearest, and among equally near
/// the lowest id, as a walk in id order would; sphere_hit's t does not depend on its tfar,
/// so passing one ulp past the closest t finds the ties. Any hit: true at the first sphere
/// on the segment.
template <bool AnyHit, bool Count>
inline bool test_leaf(const LeafSphere* spheres, std::uint32_t first, std::uint32_t count,
                      const FloatRay& r, const float* radius, Closest& c,
                      TraversalCounts* counts) {
    for (std::uint32_t s = first; s < first + count; ++s) {
        const LeafSphere& sphere = spheres[s];
        const std::uint32_t id = sphere.id();
        if (id == r.ignore_sphere) continue;
        if constexpr (Count) ++counts->sphere_tests;
        const SphereProjection p = project_center(r.origin, r.direction, sphere.center);
        if constexpr (AnyHit) {
            if (sphere_hit(p, radius[sphere.depth()], r.tnear, r.tfar) < r.tfar) {
                c = Closest{0.0f, id, s};
                return true;
            }
        } else {
            const float t = sphere_hit(p, radius[sphere.depth()], r.tnear, next_up(c.t));
            if (t < c.t || (t == c.t && c.sphere != kNoStoredSphere && id < c.sphere))
                c = Closest{t, id, s};
        }
    }
    return false;
}

/// A layout's one-ray walk, `Walker::walk<AnyHit, Count>(tree, fray, closest, counts)`, as
/// the walk GroupQueries takes (group_queries.h): rays one at a time, each answer with the
/// sphere it hit as stored. Untraceable rays are misses.
template <typename Tree, typename Walker>
struct RayByRay {
    const Tree& tree;

    template <bool AnyHit, bool Count, typename Result>
    void groups(std::span<const Ray> rays, Result&& result, TraversalCounts* counts) const {
        for (std::size_t k = 0; k < rays.size(); ++k) {
            const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
            Closest c{fray.tfar};
            if (fray.traceable) Walker::template walk<AnyHit, Count>(tree, fray, c, counts);
            RayFound found{.t = c.t, .id = c.sphere};
            if constexpr (!AnyHit && !Count) {
                if (c.sphere != kNoStoredSphere) {
                    const LeafSphere& s = tree.spheres[c.slot];
                    found.center = s.center;
                    found.radius = tree.radius[s.depth()];
                }
            }
            result(k, fray, found);
        }
    }
};

/// The kernel table of a layout's one-ray walk.
template <typename Tree, typename Walker>
BvhKernels<Tree> tree_kernels() {
    return GroupQueries<Tree, RayByRay<Tree, Walker>>::kernels();
}

}  // namespace sphereflake::bvh::SPHEREFLAKE_ISA_NS
