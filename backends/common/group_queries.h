#pragma once
// The three batch queries of every layout's walk, written once: closest hits written back as
// double hits, any-hit answers as bytes, and the counting pass that answers nothing, as the
// functions of the layout's kernel table (layout_kernels.h). Per-ISA code.
//
// A walk is a struct made from its scene, `Walk{scene}`, whose
// `groups<AnyHit, Count>(rays, result, counts)` walks `rays` a group at a time and hands each
// group's answers to `result` in one of two shapes:
//   result(k0, RayLanes<W>, FloatRayLanes<W>, FoundLanes<W, Id>): W rays in lanes from k0
//       (flake-wide, flake-procedural: the conversions run in lanes too, ray_lanes.h);
//   result(k, FloatRay, RayFound): one ray (skiparray's packets, the bvh walks).

#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "backends/common/found_lanes.h"
#include "backends/common/layout_kernels.h"
#include "core/backend.h"
#include "core/float_ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// One ray's answer: the float hit distance and sphere id, and for closest-hit queries the
/// sphere as stored (centre and radius), which to_double_hit() refines against.
struct RayFound {
    float t = 0;
    StoredSphereId id = kNoStoredSphere;
    glm::vec3 center{0.0f};
    float radius = 0;
};

// What each answer shape writes.
template <int W, typename Id>
inline void write_hits(std::span<const Ray>, Hit* hits, std::size_t k0,
                       const RayLanes<W>& lanes, const FloatRayLanes<W>& frays,
                       const FoundLanes<W, Id>& found) {
    write_double_hits<W>(lanes, frays, found, hits + k0);
}

template <int W, typename Id>
inline void write_blocked(std::uint8_t* blocked, std::size_t k0, const RayLanes<W>&,
                          const FloatRayLanes<W>& frays, const FoundLanes<W, Id>& found) {
    for (int l = 0; l < frays.n; ++l) blocked[k0 + l] = found.id[l] != FoundLanes<W, Id>::kNone;
}

inline void write_hits(std::span<const Ray> rays, Hit* hits, std::size_t k,
                       const FloatRay& fray, const RayFound& found) {
    if (found.id == kNoStoredSphere) {
        hits[k] = Hit{};
        return;
    }
    hits[k] = to_double_hit(rays[k], fray, found.t, found.center, found.radius, found.id);
}

inline void write_blocked(std::uint8_t* blocked, std::size_t k, const FloatRay&,
                          const RayFound& found) {
    blocked[k] = found.id != kNoStoredSphere;
}

/// The three queries of `Walk` over `Scene`, and the kernel table that holds them.
template <typename Scene, typename Walk>
struct GroupQueries {
    static void intersect(const Scene& s, std::span<const Ray> rays, std::span<Hit> hits) {
        Walk{s}.template groups<false, false>(
            rays,
            [&](std::size_t k, const auto&... answer) {
                write_hits(rays, hits.data(), k, answer...);
            },
            nullptr);
    }
    static void occluded(const Scene& s, std::span<const Ray> rays,
                         std::span<std::uint8_t> blocked) {
        Walk{s}.template groups<true, false>(
            rays,
            [&](std::size_t k, const auto&... answer) {
                write_blocked(blocked.data(), k, answer...);
            },
            nullptr);
    }
    static void count(const Scene& s, std::span<const Ray> rays, bool any_hit,
                      TraversalCounts& counts) {
        counts.rays += rays.size();
        const auto nothing = [](std::size_t, const auto&...) {};
        const Walk walk{s};
        if (any_hit)
            walk.template groups<true, true>(rays, nothing, &counts);
        else
            walk.template groups<false, true>(rays, nothing, &counts);
    }
    /// The table, with `build` where the layout builds in this ISA's lanes.
    template <typename Node = void>
    static LayoutKernels<Scene, Node> kernels(void (*build)(const FlakeLayout&,
                                                            Node*) = nullptr) {
        return {&intersect, &occluded, &count, build};
    }
};

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
