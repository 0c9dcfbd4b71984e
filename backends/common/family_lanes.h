#pragma once
// A node's 9 children placed in double lanes with the generator's arithmetic
// (core/flake_ring.h): what flake-procedural does for each family it visits, and what the
// stored layouts' builders do for each family they write (family_generator.h). Children
// 0-7 fill whole registers; child 8 is placed on its own, since a register for it alone
// costs a whole register's square root and division (measured: the divider bounds this).
// Per-ISA code (see simd_lanes.h).

#include <cmath>

#include <glm/vec3.hpp>

#include "backends/common/double_lanes.h"
#include "core/placement_tables.h"
#include "core/ray.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Registers of doubles that place children 0-7: 1 with AVX-512, 2 with AVX2, 4 with SSE2.
inline constexpr int kDoubleChunks = 8 / kDoubleWidth;

/// The 9 children of one node, placed in double: what each child needs to place its own
/// children (its centre and axis), structure of arrays.
struct PlacedFamily {
    alignas(64) double cx[9], cy[9], cz[9];  ///< the generator's centres
    double ax[9], ay[9], az[9];  ///< and axes (each child's direction from its parent)
    SphereId first_id;           ///< child 0's pre-order id; child j's is first + j * step
};

/// Places the children of the node at `center` with `axis`, `distance` from it, by the 2005
/// rule's rings, into `placed` (all but first_id), and hands each register of children 0-7
/// to on_chunk(c, cx, cy, cz) while it is still in registers.
template <typename OnChunk>
[[gnu::always_inline]] inline void place_ring_family(const detail::RingTables& ring,
                                                     const glm::dvec3& center,
                                                     const glm::dvec3& axis, double distance,
                                                     PlacedFamily& placed, OnChunk&& on_chunk) {
    const detail::RingFrame frame = detail::ring_frame(axis);
    for (int c = 0; c < kDoubleChunks; ++c) {
        Doubles x, y, z;
        detail::child_direction_lanes(
            axis, frame, chunk<Doubles>(ring.lift, c), chunk<Doubles>(ring.sin, c),
            chunk<Doubles>(ring.cos, c), [](Doubles v) { return sqrt_doubles(v); }, x, y, z);
        const Doubles cx = detail::child_center_lanes(center.x, x, distance),
                      cy = detail::child_center_lanes(center.y, y, distance),
                      cz = detail::child_center_lanes(center.z, z, distance);
        put_chunk(placed.cx, c, cx), put_chunk(placed.cy, c, cy), put_chunk(placed.cz, c, cz);
        put_chunk(placed.ax, c, x), put_chunk(placed.ay, c, y), put_chunk(placed.az, c, z);
        on_chunk(c, cx, cy, cz);
    }
    double x, y, z;
    detail::child_direction_lanes(
        axis, frame, ring.lift[8], ring.sin[8], ring.cos[8],
        [](double v) { return std::sqrt(v); }, x, y, z);
    placed.ax[8] = x, placed.ay[8] = y, placed.az[8] = z;
    placed.cx[8] = detail::child_center_lanes(center.x, x, distance);
    placed.cy[8] = detail::child_center_lanes(center.y, y, distance);
    placed.cz[8] = detail::child_center_lanes(center.z, z, distance);
}

/// place_ring_family() by SPD's rule: its 9 directions turned by the node's frame.
template <typename OnChunk>
[[gnu::always_inline]] inline void place_spd_family(const detail::SpdDirections& o,
                                                    const glm::dvec3& center,
                                                    const glm::dvec3& axis, double distance,
                                                    PlacedFamily& placed, OnChunk&& on_chunk) {
    const detail::SpdFrame frame = detail::spd_frame(axis);
    for (int c = 0; c < kDoubleChunks; ++c) {
        Doubles cx, cy, cz, ax, ay, az;
        detail::spd_child_lanes(frame, chunk<Doubles>(o.x, c), chunk<Doubles>(o.y, c),
                                chunk<Doubles>(o.z, c), center, distance, cx, cy, cz, ax, ay,
                                az);
        put_chunk(placed.cx, c, cx), put_chunk(placed.cy, c, cy), put_chunk(placed.cz, c, cz);
        put_chunk(placed.ax, c, ax), put_chunk(placed.ay, c, ay), put_chunk(placed.az, c, az);
        on_chunk(c, cx, cy, cz);
    }
    detail::spd_child_lanes(frame, o.x[8], o.y[8], o.z[8], center, distance, placed.cx[8],
                            placed.cy[8], placed.cz[8], placed.ax[8], placed.ay[8],
                            placed.az[8]);
}

/// The children of one node by the tables' rule (a branch per family: every node of a
/// flake takes the same way).
template <typename OnChunk>
[[gnu::always_inline]] inline void place_family(const detail::PlacementTables& tables,
                                                const glm::dvec3& center,
                                                const glm::dvec3& axis, double distance,
                                                PlacedFamily& placed, OnChunk&& on_chunk) {
    if (tables.rule == Placement::kSpd)
        place_spd_family(tables.spd, center, axis, distance, placed, on_chunk);
    else
        place_ring_family(tables.ring, center, axis, distance, placed, on_chunk);
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
