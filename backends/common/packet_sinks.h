#pragma once
// How a packet walk (nine_packet.h) accepts a sphere hit, lane by lane: the rule is the same
// for every layout (nearer, or as near with a lower id; never the ignored sphere; t past
// tnear), what differs is the width of the ids. 32-bit ids live in vector lanes and are
// taken with blends (LaneHits, flake-wide); 64-bit ids are taken one lane at a time
// (ScalarHits, flake-procedural: hits are rare next to the tests). Per-ISA code.

#include <cstdint>
#include <cstring>
#include <limits>

#include <glm/vec3.hpp>

#include "backends/common/found_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Bit l of lane l.
template <int W>
inline UInts<W> lane_bits() {
    UInts<W> bits;
    for (int l = 0; l < W; ++l) bits[l] = 1u << l;
    return bits;
}

/// Hits with 32-bit ids, kept in vector lanes.
template <int W>
struct LaneHits {
    using Id = std::uint32_t;
    static constexpr Id kNone = std::numeric_limits<Id>::max();
    Floats<W> t = splat<W>(0.0f);
    UInts<W> id = UInts<W>{} + kNone;
    // The sphere's centre, kept with each accepted hit (three blends) rather than found
    // again from its family slot per lane afterwards: that took 20-odd scalar instructions
    // per hit ray, next to some 50 for the whole packet walk per ray at level 6.
    Floats<W> cx = splat<W>(0.0f), cy = splat<W>(0.0f), cz = splat<W>(0.0f);
    UInts<W> depth{};
    UInts<W> lane_bit = lane_bits<W>();
    UInts<W> ignore;  ///< per lane; kNone where no ray is traced

    explicit LaneHits(const FloatRayLanes<W>& r)
        : ignore((lane_bit & r.traceable) != UInts<W>{} ? r.ignore : UInts<W>{} + kNone) {}

    /// Offers sphere `sphere` (centre c, at `d`) at t to the lanes of `within` (the rays
    /// whose line passes within its radius). Lowers `closest` where taken; an any-hit walk
    /// retires the lanes that took it from `live`. True when no live ray is left.
    template <bool AnyHit>
    bool offer(unsigned within, Floats<W> at, Floats<W> tnear, Id sphere, const glm::vec3& c,
               int d, Floats<W>& closest, unsigned& live) {
        const UInts<W> zero{};
        const Ints<W> lanes = (lane_bit & within) != zero;
        const UInts<W> ids = UInts<W>{} + sphere;
        const Ints<W> accept =
            lanes & (at > tnear) & (ids != ignore) &
            ((at < closest) | ((at == closest) & (id != kNone) & (ids < id)));
        const unsigned bits = mask_bits<W>(accept);
        if (!bits) return false;
        t = accept ? at : t;
        id = accept ? ids : id;
        cx = accept ? splat<W>(c.x) : cx;
        cy = accept ? splat<W>(c.y) : cy;
        cz = accept ? splat<W>(c.z) : cz;
        depth = accept ? UInts<W>{} + std::uint32_t(d) : depth;
        if constexpr (AnyHit) {
            live &= ~bits;
            closest = accept ? splat<W>(-INFINITY) : closest;
            return !live;
        } else {
            closest = accept ? at : closest;
            return false;
        }
    }

    /// Lane l's ignored sphere and its hit so far, as a single walk holds them, and the
    /// hit a single walk found for it (nine_hand_off.h).
    Id ignored(int l) const { return ignore[l]; }
    WalkFound<Id> lane(int l) const {
        return {t[l], id[l], glm::vec3(cx[l], cy[l], cz[l]), static_cast<int>(depth[l])};
    }
    void set_lane(int l, const WalkFound<Id>& f) {
        t[l] = f.t, id[l] = f.id, cx[l] = f.centre.x, cy[l] = f.centre.y, cz[l] = f.centre.z;
        depth[l] = static_cast<std::uint32_t>(f.depth);
    }

    /// The answers of lanes [0, n) into `found`; with `spheres`, each hit's centre and its
    /// depth's radius (depth_of(d) gives the row).
    template <bool Spheres, typename DepthOf>
    void write(FoundLanes<W, Id>& found, int n, DepthOf&& depth_of) const {
        std::memcpy(found.t, &t, sizeof found.t);
        std::memcpy(found.id, &id, sizeof found.id);
        if constexpr (Spheres) {
            std::memcpy(found.cx, &cx, sizeof found.cx);
            std::memcpy(found.cy, &cy, sizeof found.cy);
            std::memcpy(found.cz, &cz, sizeof found.cz);
            for (int l = 0; l < n; ++l) {
                if (id[l] == kNone) continue;
                const auto& row = depth_of(static_cast<int>(depth[l]));
                found.radius[l] = row.radius;
                found.inverse_radius[l] = row.inverse_radius;
            }
        }
    }
};

/// Hits with ids of any width (64 bits for flake-procedural), taken one lane at a time.
template <int W, typename IdType>
struct ScalarHits {
    using Id = IdType;
    static constexpr Id kNone = std::numeric_limits<Id>::max();
    float t[W] = {};
    Id id[W];
    glm::vec3 centre[W];
    int depth[W] = {};
    const Id* ignore;  ///< ray l's ignored sphere, all its bits

    explicit ScalarHits(const Id* ignored) : ignore(ignored) {
        for (Id& i : id) i = kNone;
    }

    template <bool AnyHit>
    bool offer(unsigned within, Floats<W> at, Floats<W> tnear, Id sphere, const glm::vec3& c,
               int d, Floats<W>& closest, unsigned& live) {
        unsigned candidates = within & cmp_bits<Cmp::kGt, W>(at, tnear) &
                              cmp_bits<Cmp::kLe, W>(at, closest) & live;
        for (; candidates; candidates &= candidates - 1) {
            const int l = __builtin_ctz(candidates);
            if (sphere == ignore[l]) continue;
            if (!(at[l] < closest[l]) &&
                !(at[l] == closest[l] && id[l] != kNone && sphere < id[l]))
                continue;
            t[l] = at[l], id[l] = sphere, centre[l] = c, depth[l] = d;
            if constexpr (AnyHit) {
                live &= ~(1u << l);
                closest[l] = -INFINITY;
            } else {
                closest[l] = at[l];
            }
        }
        return AnyHit && !live;
    }

    Id ignored(int l) const { return ignore[l]; }
    WalkFound<Id> lane(int l) const { return {t[l], id[l], centre[l], depth[l]}; }
    void set_lane(int l, const WalkFound<Id>& f) {
        t[l] = f.t, id[l] = f.id, centre[l] = f.centre, depth[l] = f.depth;
    }

    template <bool Spheres, typename DepthOf>
    void write(FoundLanes<W, Id>& found, int n, DepthOf&& depth_of) const {
        for (int l = 0; l < n; ++l) {
            found.t[l] = t[l];
            found.id[l] = id[l];
            if constexpr (Spheres)
                if (id[l] != kNone) found.set_sphere(l, centre[l], depth_of(depth[l]));
        }
    }
};

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
