#include "core/flake.h"

#include <array>
#include <cmath>

#include "core/exact_math.h"

namespace sphereflake {

FlakeLayout::FlakeLayout(int level) : level_(level) {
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

/// The 2005 frame: b1 is the axis with one component negated, then two cross products.
void frame_of(const glm::dvec3& axis, glm::dvec3& b1, glm::dvec3& b2) {
    const glm::dvec3 n = normalize(axis);
    const double xx = n.x * n.x, yy = n.y * n.y, zz = n.z * n.z;
    if ((xx != 1.0) & (yy != 1.0) & (zz != 1.0)) {
        b1 = n;
        if (yy > xx) {
            if (yy > zz)
                b1.y = -b1.y;
            else
                b1.z = -b1.z;
        } else if (zz > xx) {
            b1.z = -b1.z;
        } else {
            b1.x = -b1.x;
        }
    } else {
        b1 = glm::dvec3(n.z, n.x, n.y);  // an axis-aligned n; the classic scene never gets here
    }
    b2 = cross(n, b1);
    b1 = cross(n, b2);
}

/// The sines and cosines of the ring angles. The 2005 running angle starts at 0 at every
/// node and takes the same nine values there, so they are computed once, with the very
/// calls and steps of 2005 (same bits), instead of 18 transcendentals per node (sin/cos were
/// 17% of a level-9 build).
struct RingAngles {
    std::array<double, 9> sin, cos;

    RingAngles() {
        const double pi = M_PI;
        const double lower_step = (2 * pi) / 6, upper_step = (2 * pi) / 3;
        double angle = 0;  // one running angle across both rings, as in 2005
        for (int i = 0; i < 9; ++i) {
            // Through a volatile, so that the compiler cannot fold the calls: GCC at -O3
            // folds them to correctly rounded constants, and cos of the ninth angle then
            // differs from glibc's, which the 2005 program called, in its last bit.
            const volatile double at = angle;
            sin[static_cast<std::size_t>(i)] = std::sin(at);
            cos[static_cast<std::size_t>(i)] = std::cos(at);
            angle += i < 6 ? lower_step : upper_step;
            if (i == 5) angle -= lower_step / 3;
        }
    }
};

}  // namespace

std::array<ChildPlacement, 9> place_children(const glm::dvec3& center, const glm::dvec3& axis,
                                             double radius, double child_radius) {
    static const RingAngles ring;
    glm::dvec3 b1, b2;
    frame_of(axis, b1, b2);
    const double distance = radius + child_radius;

    std::array<ChildPlacement, 9> children;
    for (std::size_t i = 0; i < 9; ++i) {
        const double lift = i < 6 ? -0.2 : 0.6;  // lower ring of 6, then upper ring of 3
        const glm::dvec3 dir = normalize((axis * lift + b1 * ring.sin[i]) + b2 * ring.cos[i]);
        children[i] = {center + dir * distance, dir};
    }
    return children;
}

}  // namespace detail
}  // namespace sphereflake
