#include "core/flake.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/exact_math.h"
#include "core/flake_ring.h"

namespace sphereflake {

FlakeLayout::FlakeLayout(int level) : level_(level) {
    if (level < 1 || level > kMaxProceduralLevel)
        throw std::invalid_argument("a flake layout takes levels 1 to " +
                                    std::to_string(kMaxProceduralLevel) + ", got " +
                                    std::to_string(level));
    std::uint64_t skip = flake_sphere_count(level);
    double radius = 1.0;
    for (int d = 0; d < level; ++d) {
        const int height = level - d;
        // The 2005 program passes (parent_skip - 9) / 9 down, at least 1, and leaves get 1.
        if (d > 0) skip = std::max<std::uint64_t>((skip - 9) / 9, 1);
        depths_[static_cast<std::size_t>(d)] =
            FlakeDepth{radius, height, flake_sphere_count(height), height == 1 ? 1 : skip};
        radius = (radius * 1) / 3;
    }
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

std::array<ChildPlacement, 9> place_children(const glm::dvec3& center, const glm::dvec3& axis,
                                             double radius, double child_radius) {
    static const RingAngles& ring = ring_angles();
    const RingFrame frame = ring_frame(axis);
    const double distance = radius + child_radius;

    std::array<ChildPlacement, 9> children;
    for (std::size_t i = 0; i < 9; ++i) {
        const glm::dvec3 dir = child_direction(axis, frame, ring, i);
        children[i] = {child_center(center, dir, distance), dir};
    }
    return children;
}

}  // namespace detail
}  // namespace sphereflake
