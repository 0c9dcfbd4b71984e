#include "core/flake.h"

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

}  // namespace

std::array<ChildPlacement, 9> place_children(const glm::dvec3& center, const glm::dvec3& axis,
                                             double radius, double child_radius) {
    glm::dvec3 b1, b2;
    frame_of(axis, b1, b2);
    const double pi = M_PI;
    const double lower_step = (2 * pi) / 6, upper_step = (2 * pi) / 3;
    const double distance = radius + child_radius;

    std::array<ChildPlacement, 9> children;
    double angle = 0;  // one running angle across both rings, as in 2005
    auto place = [&](int i, double lift) {
        const glm::dvec3 dir =
            normalize((axis * lift + b1 * std::sin(angle)) + b2 * std::cos(angle));
        children[static_cast<std::size_t>(i)] = {center + dir * distance, dir};
    };
    for (int i = 0; i < 6; ++i) {
        place(i, -0.2);
        angle += lower_step;
    }
    angle -= lower_step / 3;
    for (int i = 6; i < 9; ++i) {
        place(i, 0.6);
        angle += upper_step;
    }
    return children;
}

}  // namespace detail
}  // namespace sphereflake
