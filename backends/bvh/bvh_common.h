#pragma once
// What the generic BVH layouts share: the flake's spheres and an Embree-built tree over
// their boxes, the ray set-up for slab tests, the leaf test with the lowest-id tie rule,
// and the per-ray loop. A layout adds its node struct, its flattening and its walk.

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <glm/common.hpp>

#include "backends/bvh/bvh_nodes.h"
#include "backends/embree/embree_bvh_builder.h"
#include "core/backend.h"
#include "core/flake.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::bvh {

using Radii = std::array<float, kMaxFlakeLevel>;

/// The flake's spheres in id order, their radii per depth, and Embree's tree over them.
struct BuiltFlake {
    std::vector<LeafSphere> by_id;
    Radii radius{};
    std::unique_ptr<BuiltBvh> tree;
};

/// Generates the flake of `level` levels and builds the tree (throws std::invalid_argument
/// above kMaxBvhLevel).
BuiltFlake build_flake_bvh(int level, const BvhBuildSettings& settings);

/// The float box of a sphere, grown so that no rounding of the float walk can lose a hit
/// the shared sphere test finds (the reasoning is in bvh_build.cpp).
BuildBox conservative_box(const LeafSphere& sphere, const Radii& radius);

/// The box of nothing: every union leaves the other box as it is.
inline BuildBox empty_box() {
    return {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
}

inline BuildBox box_union(const BuildBox& a, const BuildBox& b) {
    return {glm::min(a.lower, b.lower), glm::max(a.upper, b.upper)};
}

/// The box of the spheres `ids` (a leaf the builder made the root).
inline BuildBox leaf_box(std::span<const std::uint32_t> ids, const BuiltFlake& flake) {
    BuildBox box = empty_box();
    for (const std::uint32_t id : ids)
        box = box_union(box, conservative_box(flake.by_id[id], flake.radius));
    return box;
}

/// The closest hit so far: distance, sphere id (for the tie rule) and leaf slot.
struct Closest {
    float t;
    std::uint32_t sphere = kNoSphere;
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
                      const FloatRay& r, const Radii& radius, Closest& c,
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
            if (t < c.t || (t == c.t && c.sphere != kNoSphere && id < c.sphere))
                c = Closest{t, id, s};
        }
    }
    return false;
}

/// Converts each ray, walks it with `walk(fray, closest)` and hands the answer to
/// `result(k, fray, closest)`. Untraceable rays are misses.
template <typename Walk, typename Result>
void trace_each(std::span<const Ray> rays, Walk&& walk, Result&& result) {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
        Closest c{fray.tfar};
        if (fray.traceable) walk(fray, c);
        result(k, fray, c);
    }
}

/// The closest-hit, any-hit and counting entry points every BVH layout shares, given its
/// `walk<AnyHit, Count>(fray, closest, counts)`.
template <typename Layout>
class BvhBackend : public Backend {
  public:
    static constexpr int kMaxLevel = kMaxBvhLevel;
    explicit BvhBackend(const BvhBuildSettings& settings) : settings_(settings) {}

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override {
        trace_each(
            rays,
            [&](const FloatRay& r, Closest& c) { layout().template walk<false, false>(r, c); },
            [&](std::size_t k, const FloatRay& r, const Closest& c) {
                if (c.sphere == kNoSphere) {
                    hits[k] = Hit{};
                    return;
                }
                const LeafSphere& s = spheres_[c.slot];
                hits[k] =
                    to_double_hit(rays[k], r, c.t, s.center, radius_[s.depth()], c.sphere);
            });
    }
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override {
        trace_each(
            rays,
            [&](const FloatRay& r, Closest& c) { layout().template walk<true, false>(r, c); },
            [&](std::size_t k, const FloatRay&, const Closest& c) {
                blocked[k] = c.sphere != kNoSphere;
            });
    }
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override {
        TraversalCounts counts;
        counts.rays = rays.size();
        const auto ignore = [](std::size_t, const FloatRay&, const Closest&) {};
        if (any_hit)
            trace_each(
                rays,
                [&](const FloatRay& r, Closest& c) {
                    layout().template walk<true, true>(r, c, &counts);
                },
                ignore);
        else
            trace_each(
                rays,
                [&](const FloatRay& r, Closest& c) {
                    layout().template walk<false, true>(r, c, &counts);
                },
                ignore);
        return counts;
    }

  protected:
    const Layout& layout() const { return static_cast<const Layout&>(*this); }
    std::uint64_t sphere_bytes() const { return spheres_.size() * sizeof(LeafSphere); }

    BvhBuildSettings settings_;
    std::vector<LeafSphere> spheres_;  ///< in leaf order
    Radii radius_{};
};

}  // namespace sphereflake::bvh
