#pragma once
// What a walk found for each lane of a group, and core/float_ray.h's to_double_hit() for W
// hits at once: the float t refined in double against the stored sphere, lane by lane, with
// the scalar form's operations and bits. Per-ISA code (see simd_lanes.h).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

#include "backends/common/ray_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// A walk's answer for one ray: the sphere, its float t, its float centre and depth.
template <typename Id>
struct WalkFound {
    static constexpr Id kNone = std::numeric_limits<Id>::max();
    float t = 0;
    Id id = kNone;
    glm::vec3 centre{0.0f};
    int depth = 0;
};

/// What a walk found for each lane of a group: the float t, the sphere and its centre and
/// radius as stored, and 1.0 / double(radius) (the same for every sphere of a depth, so a
/// layout keeps it per depth instead of dividing per hit). `Id` is the layout's own id: the
/// stored layouts' 32 bits, or SphereId. id kNone (kNoStoredSphere, or kNoSphere): a miss.
template <int W, typename Id = StoredSphereId>
struct FoundLanes {
    static constexpr Id kNone = std::numeric_limits<Id>::max();
    float t[W] = {};
    Id id[W];
    float cx[W] = {}, cy[W] = {}, cz[W] = {}, radius[W] = {};
    double inverse_radius[W] = {};

    FoundLanes() {
        for (auto& i : id) i = kNone;
    }

    /// Lane l's sphere: its centre as stored, and `depth`'s radius and 1 / radius (any
    /// layout's per-depth row with those two members).
    template <typename Depth>
    void set_sphere(int l, const glm::vec3& centre, const Depth& depth) {
        cx[l] = centre.x, cy[l] = centre.y, cz[l] = centre.z;
        radius[l] = depth.radius;
        inverse_radius[l] = depth.inverse_radius;
    }
};

/// to_double_hit() of every lane with a hit, written to hits[0, n) with the id widened to
/// SphereId; misses get Hit{}.
template <int W, typename Id>
inline void write_double_hits(const RayLanes<W>& r, const FloatRayLanes<W>& f,
                              const FoundLanes<W, Id>& found, Hit* hits) {
    for (int c = 0; c * kDoubleWidth < f.n; ++c) {
        const int end = std::min(f.n, (c + 1) * kDoubleWidth);
        bool any = false;
        for (int l = c * kDoubleWidth; l < end; ++l) any |= found.id[l] != found.kNone;
        if (!any) {
            // Every lane missed: no square root and division for them (the sky around the
            // flake is whole registers of misses).
            for (int l = c * kDoubleWidth; l < end; ++l) hits[l] = Hit{};
            continue;
        }
        const auto widen = [&](const float* lanes) {
            return __builtin_convertvector(chunk<HalfFloats>(lanes, c), Doubles);
        };
        const DoubleVec3 o{chunk<Doubles>(r.ox, c), chunk<Doubles>(r.oy, c),
                           chunk<Doubles>(r.oz, c)};
        const DoubleVec3 d{chunk<Doubles>(r.dx, c), chunk<Doubles>(r.dy, c),
                           chunk<Doubles>(r.dz, c)};
        const DoubleVec3 centre{widen(found.cx), widen(found.cy), widen(found.cz)};
        const Doubles radius = widen(found.radius);
        const Doubles estimate = chunk<Doubles>(f.t_base, c) + widen(found.t);

        const DoubleVec3 off{o.x - centre.x, o.y - centre.y, o.z - centre.z};
        const Doubles b = -dot(off, d);
        const DoubleVec3 closest{off.x + d.x * b, off.y + d.y * b, off.z + d.z * b};
        const Doubles r_sq = radius * radius;
        const Doubles disc = r_sq - dot(closest, closest);
        const Doubles q = b + copysign_doubles(sqrt_doubles(disc), b);
        const Doubles other = (dot(off, off) - r_sq) / q;
        Doubles refined = abs_doubles(q - estimate) < abs_doubles(other - estimate) ? q : other;
        refined = (refined > chunk<Doubles>(r.tnear, c)) & (refined < chunk<Doubles>(r.tfar, c))
                      ? refined
                      : estimate;
        refined = disc >= splat_double(0.0) ? refined : estimate;

        const Doubles inverse = chunk<Doubles>(found.inverse_radius, c);
        const DoubleVec3 normal{(o.x + d.x * refined - centre.x) * inverse,
                                (o.y + d.y * refined - centre.y) * inverse,
                                (o.z + d.z * refined - centre.z) * inverse};
        for (int i = 0; i < kDoubleWidth; ++i) {
            const int l = c * kDoubleWidth + i;
            if (l >= f.n) break;
            if (found.id[l] == found.kNone) {
                hits[l] = Hit{};
                continue;
            }
            hits[l] =
                Hit{refined[i], {normal.x[i], normal.y[i], normal.z[i]}, SphereId{found.id[l]}};
        }
    }
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
