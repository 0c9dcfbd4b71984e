#pragma once
// One ray through the procedural flake: each family it visits is placed on the spot, in
// double, from its parent's centre and axis with the generator's arithmetic; the 9 centres
// rounded to float then meet the ray in lanes exactly as flake-wide's stored ones do (the 9
// spheres, the 9 child bounds), and the children met are pushed nearest entry last, so that
// they pop first. Per-ISA code.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "backends/common/family_lanes.h"
#include "backends/common/family_visit.h"
#include "backends/common/interleave.h"
#include "backends/common/ray_lanes.h"
#include "backends/common/sphere_lanes.h"
#include "backends/flake-procedural/procedural_scene.h"
#include "core/float_ray.h"
#include "core/sphere_test.h"

namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS {

using namespace sphereflake::SPHEREFLAKE_ISA_NS;

/// Float registers that hold a family's 9 centres: 1 with AVX-512, 2 with AVX2, 3 with SSE2.
inline constexpr int kFloatChunks = kFamilyChunks<kWidth>;
static_assert(kWidth == 2 * kDoubleWidth, "a float register holds two of doubles");

/// The 9 float centres of a placed family, as the stored layouts round them, in the float
/// registers the lane tests take (lanes past 8 are padding).
struct FloatFamily {
    Floats<kWidth> x[kFloatChunks], y[kFloatChunks], z[kFloatChunks];
};

/// Two halves of rounded doubles as one float register, without a trip through memory (a
/// store of halves then a load of the whole stalls on store forwarding).
inline Floats<kWidth> join_halves(HalfFloats lo, HalfFloats hi) {
#if defined(__AVX512F__)
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14,
                                   15);
#elif defined(__AVX__)
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3);
#endif
}

/// Places the children of the node at `center` with `axis` `distance` from it, in double
/// lanes with the generator's arithmetic (family_lanes.h), and rounds them to float.
[[gnu::always_inline]] inline void place_rounded_family(const ProceduralScene& s,
                                                        const glm::dvec3& center,
                                                        const glm::dvec3& axis, double distance,
                                                        PlacedFamily& placed,
                                                        FloatFamily& rounded) {
    HalfFloats fx[2 * kFloatChunks] = {}, fy[2 * kFloatChunks] = {}, fz[2 * kFloatChunks] = {};
    place_family(s.ring, center, axis, distance, placed,
                 [&](int c, Doubles cx, Doubles cy, Doubles cz) {
                     fx[c] = __builtin_convertvector(cx, HalfFloats);
                     fy[c] = __builtin_convertvector(cy, HalfFloats);
                     fz[c] = __builtin_convertvector(cz, HalfFloats);
                 });
    fx[kDoubleChunks][0] = static_cast<float>(placed.cx[8]);
    fy[kDoubleChunks][0] = static_cast<float>(placed.cy[8]);
    fz[kDoubleChunks][0] = static_cast<float>(placed.cz[8]);
    for (int c = 0; c < kFloatChunks; ++c) {
        rounded.x[c] = join_halves(fx[2 * c], fx[2 * c + 1]);
        rounded.y[c] = join_halves(fy[2 * c], fy[2 * c + 1]);
        rounded.z[c] = join_halves(fz[2 * c], fz[2 * c + 1]);
    }
}

/// Places the family of node `lane` of families[parent_depth] into families[parent_depth +
/// 1] (its double centres and axes, and its first id), and its float centres into `rounded`:
/// what a walk does when it visits that node, single ray or packet.
[[gnu::always_inline]] inline PlacedFamily& place_child_family(const ProceduralScene& s,
                                                               PlacedFamily* families,
                                                               int parent_depth, int lane,
                                                               FloatFamily& rounded) {
    const PlacedFamily& from = families[parent_depth];
    const auto j = static_cast<std::size_t>(lane);
    PlacedFamily& placed = families[parent_depth + 1];
    placed.first_id =
        from.first_id + j * s.depths[static_cast<std::size_t>(parent_depth)].id_step + 1;
    place_rounded_family(s, glm::dvec3(from.cx[j], from.cy[j], from.cz[j]),
                         glm::dvec3(from.ax[j], from.ay[j], from.az[j]),
                         s.depths[static_cast<std::size_t>(parent_depth + 1)].distance, placed,
                         rounded);
    return placed;
}

/// A walk's answer for one ray: the sphere, its float t, its float centre and depth.
struct Found {
    float t = 0;
    SphereId id = kNoSphere;
    glm::vec3 center{0.0f};
    int depth = 0;
};

/// A node still to visit: lane `lane` of the family placed at `depth`.
struct StackEntry {
    float along;  ///< b of the node's centre: the visiting order (siblings share a radius)
    float disc;   ///< bound_sq - miss_sq: with `along`, where the ray enters the bound
    std::int32_t depth;
    std::int32_t lane;
};

/// Deep enough for 9 pending children at every depth of the deepest flake.
inline constexpr int kStackSize = 9 * kMaxProceduralLevel + 1;

/// One ray's walk, a family at a time, so that several rays can be kept in flight (as
/// flake-wide's, wide_single.h: the core overlaps the dependent chains of rays in turn).
///
/// Why a family per depth is enough: the stack holds depths in non-decreasing order from
/// bottom to top (a visit pops the top entry, of depth d, and pushes depth d + 1), so when a
/// node of depth d is visited no entry of depth d + 1 is pending, and `families[d + 1]`,
/// which only such entries read, is free to hold the new node's children.
template <bool AnyHit, bool Count>
struct SingleWalker {
    static constexpr int W = kWidth;

    FloatRay r;
    SphereId ignore;  ///< the ray's ignored sphere, all 64 bits of it
    float closest;
    Found found;
    int top = 0;
    StackEntry stack[kStackSize];
    /// families[d]: the children placed at depth d; families[0] holds the root alone.
    PlacedFamily families[kMaxProceduralLevel];

    /// Tests the root sphere and bound, scalar (flake-wide tests them for a whole group in
    /// lanes, wide_group_start.h; the same tests); afterwards
    /// done() tells whether any family is left to visit.
    void start(const ProceduralScene& s, const FloatRay& ray, SphereId ignore_sphere) {
        r = ray;
        ignore = ignore_sphere;
        found = Found{};
        top = 0;
        if (!r.traceable) return;
        closest = r.tfar;
        const SphereProjection p = project_center(r.origin, r.direction, glm::vec3(0.0f));
        if (ignore != 0) {
            const float t = sphere_hit(p, s.depths[0].radius, r.tnear, closest);
            if (t < closest) {
                closest = t;
                found = Found{t, 0, glm::vec3(0.0f), 0};
                if constexpr (AnyHit) return;
            }
        }
        if (s.level == 1 || !segment_meets_ball(p, s.depths[0].bound_sq, r.tnear, closest))
            return;
        PlacedFamily& root = families[0];
        root.cx[0] = root.cy[0] = root.cz[0] = 0.0;
        root.ax[0] = s.root_axis.x, root.ay[0] = s.root_axis.y, root.az[0] = s.root_axis.z;
        root.first_id = 0;
        stack[top++] = StackEntry{r.tnear, INFINITY, 0, 0};
    }

    bool done() const { return top == 0; }

    /// Pops one pending node, places its children and tests them.
    [[gnu::always_inline]] inline void step(const ProceduralScene& s, TraversalCounts* counts) {
        const StackEntry e = stack[--top];
        // Entered beyond the closest hit: b - sqrt(disc) > closest, without the root. As near
        // as the hit is kept: a lower id may still tie.
        const float to_far = e.along - closest;
        if (to_far > 0 && to_far * to_far > e.disc) return;

        // Place the children in double, as the generator does, and round them to float.
        const int depth = e.depth + 1;  // the children's
        const ProceduralDepth& child = s.depths[static_cast<std::size_t>(depth)];
        FloatFamily f;
        const PlacedFamily& placed = place_child_family(s, families, e.depth, e.lane, f);
        const bool inner = depth + 1 < s.level;
        if constexpr (Count) {
            ++counts->nodes;
            counts->sphere_tests += 9;
            if (inner) counts->bound_tests += 9;
        }
        const int base = top;
        const bool ended = visit_family<W>(
            r, child.radius_sq, child.bound_sq, inner, closest,
            [&](int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
                x = f.x[c], y = f.y[c], z = f.z[c];
            },
            [&](int j, float t) {
                const SphereId id = placed.first_id + SphereId(j) * child.id_step;
                if (id == ignore || !better(t, id, closest, found)) return false;
                closest = t;
                found = Found{
                    t, id, glm::vec3(f.x[j / W][j % W], f.y[j / W][j % W], f.z[j / W][j % W]),
                    depth};
                return AnyHit;
            },
            [&](int j, float along, float disc) {
                push_sorted(stack, base, top, StackEntry{along, disc, depth, j});
            });
        if (ended) top = 0;
    }
};

/// Rays 0 to n - 1, kInFlight at a time stepped in turn; calls done(k, found) as each one
/// finishes. ignore[k] is ray k's ignored sphere.
template <bool AnyHit, bool Count, int kInFlight, typename Done>
void walk_interleaved(const ProceduralScene& s, const FloatRay* rays, const SphereId* ignore,
                      int n, TraversalCounts* counts, Done&& done) {
    using Walker = SingleWalker<AnyHit, Count>;
    Walker w[kInFlight];
    walk_in_turn<kInFlight>(
        w, n,
        [&](Walker& walker, int k) {
            walker.start(s, rays[k], ignore[k]);
            if (!walker.done()) return true;
            done(k, walker.found);
            return false;
        },
        [&](Walker& walker) { walker.step(s, counts); },
        [&](int k, const Walker& walker) { done(k, walker.found); });
}

}  // namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS
