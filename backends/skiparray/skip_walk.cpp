// The skip array's packet walk for one ISA: compiled once per variant (isa_variants.cmake)
// with SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it. The lanes are the shared ones
// (backends/common/simd_lanes.h); each ray's spheres still get the shared scalar test, so the
// answers equal a one-ray walk's at every width.

#include <algorithm>
#include <cmath>

#include "backends/common/group_queries.h"
#include "backends/common/simd_lanes.h"
#include "backends/skiparray/skip_scene.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::skip {
namespace SPHEREFLAKE_ISA_NS {
namespace {

using namespace ::sphereflake::SPHEREFLAKE_ISA_NS;

// One register of lanes: 4 with SSE2, 8 with AVX2, 16 with AVX-512 (16 measured 4-7% faster
// than 8 at levels 6 and 8, docs/experiments.md). Eight lanes split over SSE registers measured
// slower than one ray at a time.
constexpr int W = kWidth;
using F = Floats<W>;

/// Walks the array once for up to W rays (coherent rays share most of their walk): a subtree
/// is skipped when every ray misses its bound.
template <bool AnyHit, bool Count>
void walk_packet(const SkipScene& s, const FloatRay* rays, int n, float* closest_out,
                 std::uint32_t* found, TraversalCounts* counts) {
    // Lanes without a ray get an empty segment, so they never meet a bound.
    F ox{}, oy{}, oz{}, dx{}, dy{}, dz{}, tnear = splat<W>(INFINITY),
                                          closest = splat<W>(-INFINITY);
    unsigned live = 0;
    for (int l = 0; l < n; ++l) {
        found[l] = kNoStoredSphere;
        if (!rays[l].traceable) continue;
        const FloatRay& r = rays[l];
        ox[l] = r.origin.x, oy[l] = r.origin.y, oz[l] = r.origin.z;
        dx[l] = r.direction.x, dy[l] = r.direction.y, dz[l] = r.direction.z;
        tnear[l] = r.tnear, closest[l] = r.tfar;
        live |= 1u << l;
    }
    const SkipNode* const nodes = s.nodes;
    const std::uint64_t count = live ? s.count : 0;
    std::uint64_t i = 0;
    while (i < count) {
        const SkipNode& node = nodes[i];
        const SkipDepth& depth = s.depths[node.depth];
        if constexpr (Count) counts->nodes += static_cast<unsigned>(__builtin_popcount(live));
        // project_center() for every lane, operation for operation.
        const F fx = ox - node.center.x, fy = oy - node.center.y, fz = oz - node.center.z;
        const F b = -(fx * dx + fy * dy + fz * dz);
        const F lx = fx + b * dx, ly = fy + b * dy, lz = fz + b * dz;
        const F miss_sq = lx * lx + ly * ly + lz * lz;

        // Skip the subtree when no ray's segment meets its bound. segment_meets_ball()
        // without the square root: entry b - s < closest and exit b + s > tnear.
        if (depth.bound_sq > 0) {
            if constexpr (Count)
                counts->bound_tests += static_cast<unsigned>(__builtin_popcount(live));
            const F disc = depth.bound_sq - miss_sq;
            const F to_far = b - closest, to_near = tnear - b;
            const Ints<W> meets = (disc >= 0) & ((to_far < 0) | (to_far * to_far < disc)) &
                                  ((to_near < 0) | (to_near * to_near < disc));
            if (!mask_bits<W>(meets)) {
                i += depth.skip;
                continue;
            }
        }
        // Lanes whose ray passes within the sphere's radius get the shared scalar test.
        unsigned candidates = cmp_bits<Cmp::kGe, W>(depth.radius_sq - miss_sq, F{}) & live;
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

/// The walk GroupQueries takes (group_queries.h): `rays` converted packet by packet and
/// walked, each ray's answer handed to result(k, float ray, RayFound).
struct Walk {
    const SkipScene& s;

    template <bool AnyHit, bool Count, typename Result>
    void groups(std::span<const Ray> rays, Result&& result, TraversalCounts* counts) const {
        for (std::size_t k0 = 0; k0 < rays.size(); k0 += W) {
            const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - k0));
            FloatRay frays[W];
            float closest[W];
            std::uint32_t found[W];
            for (int l = 0; l < n; ++l) frays[l] = to_float_ray(rays[k0 + l], kFlakeSceneBall);
            walk_packet<AnyHit, Count>(s, frays, n, closest, found, counts);
            for (int l = 0; l < n; ++l) {
                RayFound f{.id = found[l]};
                if (f.id != kNoStoredSphere) {  // closest[l] is written only for a hit
                    f.t = closest[l];
                    if constexpr (!AnyHit && !Count) {
                        const SkipNode& node = s.nodes[f.id];
                        f.center = node.center;
                        f.radius = s.depths[node.depth].radius;
                    }
                }
                result(k0 + l, frays[l], f);
            }
        }
    }
};

using Queries = GroupQueries<SkipScene, Walk>;

}  // namespace
void build_nodes(const FlakeLayout& layout, SkipNode* nodes);  // skip_build.cpp
}  // namespace SPHEREFLAKE_ISA_NS

SkipKernels SPHEREFLAKE_KERNELS() {
    return SPHEREFLAKE_ISA_NS::Queries::kernels(&SPHEREFLAKE_ISA_NS::build_nodes);
}

}  // namespace sphereflake::skip
