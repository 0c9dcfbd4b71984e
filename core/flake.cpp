#include "core/flake.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/exact_math.h"
#include "core/flake_ring.h"
#include "core/flake_spd.h"
#include "core/placement_tables.h"

namespace sphereflake {

FlakeLayout::FlakeLayout(int level, Placement placement)
    : level_(level), placement_(placement) {
    if (level < 1 || level > kMaxProceduralLevel)
        throw std::invalid_argument("a flake layout takes levels 1 to " +
                                    std::to_string(kMaxProceduralLevel) + ", got " +
                                    std::to_string(level));
    std::uint64_t skip = flake_sphere_count(level);
    const bool spd = placement == Placement::kSpd;
    double radius = spd ? 0.5 : 1.0, distance = 0.0;
    for (int d = 0; d < level; ++d) {
        const int height = level - d;
        // The 2005 program passes (parent_skip - 9) / 9 down, at least 1, and leaves get 1.
        if (d > 0) skip = std::max<std::uint64_t>((skip - 9) / 9, 1);
        depths_[static_cast<std::size_t>(d)] = FlakeDepth{
            radius, distance, height, flake_sphere_count(height), height == 1 ? 1 : skip};
        // Each rule's own operations: 2005 divides by 3 and adds the radii, SPD multiplies
        // by 1/3 and scales the parent's radius by 1 + 1/3 (balls.c).
        const double child = spd ? radius * (1.0 / 3.0) : (radius * 1) / 3;
        distance = spd ? radius * (1.0 + 1.0 / 3.0) : radius + child;
        radius = child;
    }
}

glm::dvec3 FlakeLayout::root_axis() const {
    return placement_ == Placement::kSpd ? glm::dvec3(0.0, 0.0, 1.0) : flake_root_axis();
}

glm::dvec3 flake_root_axis() {
    return normalize(glm::dvec3(0.25, 1.0, -0.5));
}

namespace detail {
namespace {

/// The ring's sines and cosines, computed once instead of 18 transcendentals per node
/// (sin/cos were 17% of a level-9 build), with the very calls and steps of 2005 (same bits).
RingAngles compute_ring_angles() {
    RingAngles ring;
    const double pi = M_PI;
    const double lower_step = (2 * pi) / 6, upper_step = (2 * pi) / 3;
    double angle = 0;  // one running angle across both rings, as in 2005
    for (std::size_t i = 0; i < 9; ++i) {
        // Through a volatile, so that the compiler cannot fold the calls: GCC at -O3 folds
        // them to correctly rounded constants, and cos of the ninth angle then differs from
        // glibc's, which the 2005 program called, in its last bit.
        const volatile double at = angle;
        ring.sin[i] = std::sin(at);
        ring.cos[i] = std::cos(at);
        ring.lift[i] = i < 6 ? -0.2 : 0.6;  // lower ring of 6, then upper ring of 3
        angle += i < 6 ? lower_step : upper_step;
        if (i == 5) angle -= lower_step / 3;
    }
    return ring;
}

}  // namespace

const RingAngles& ring_angles() {
    static const RingAngles ring = compute_ring_angles();
    return ring;
}

RingTables ring_tables() {
    const RingAngles& ring = ring_angles();
    RingTables tables;
    for (std::size_t i = 0; i < 9; ++i)
        tables.sin[i] = ring.sin[i], tables.cos[i] = ring.cos[i], tables.lift[i] = ring.lift[i];
    return tables;
}

const SpdDirections& spd_directions() {
    static const SpdDirections directions = [] {
        SpdDirections o;
        const double deg = M_PI / 180, upper_z = std::sqrt(2.0 / 3.0),
                     upper_xy = std::sqrt(1.0 / 3.0);
        for (int k = 0; k < 3; ++k) {
            const double azimuth[3] = {45.0 + 120 * k, 15.0 + 120 * k, 75.0 + 120 * k};
            for (int m = 0; m < 3; ++m) {
                const double xy = m == 0 ? upper_xy : 1.0;
                o.x[3 * k + m] = xy * std::cos(azimuth[m] * deg);
                o.y[3 * k + m] = xy * std::sin(azimuth[m] * deg);
                o.z[3 * k + m] = m == 0 ? upper_z : 0.0;
            }
        }
        return o;
    }();
    return directions;
}

PlacementTables placement_tables(Placement rule) {
    PlacementTables tables;
    tables.rule = rule;
    tables.ring = ring_tables();
    tables.spd = spd_directions();
    return tables;
}

std::array<ChildPlacement, 9> place_children(Placement rule, const glm::dvec3& center,
                                             const glm::dvec3& axis, double distance) {
    std::array<ChildPlacement, 9> children;
    if (rule == Placement::kSpd) {
        static const SpdDirections& o = spd_directions();
        const SpdFrame frame = spd_frame(axis);
        for (std::size_t i = 0; i < 9; ++i) {
            ChildPlacement& c = children[i];
            spd_child_lanes(frame, o.x[i], o.y[i], o.z[i], center, distance, c.center.x,
                            c.center.y, c.center.z, c.axis.x, c.axis.y, c.axis.z);
        }
        return children;
    }
    static const RingAngles& ring = ring_angles();
    const RingFrame frame = ring_frame(axis);

    for (std::size_t i = 0; i < 9; ++i) {
        const glm::dvec3 dir = child_direction(axis, frame, ring, i);
        children[i] = {child_center(center, dir, distance), dir};
    }
    return children;
}

}  // namespace detail
}  // namespace sphereflake
