#include <stdexcept>
#include <string>

#include "backends/bvh/bvh_common.h"

namespace sphereflake::bvh {

// Why the box is grown by r 2^-14 + 2^-16 (about 1.5e-5) and not just rounded outwards:
// the walk's slab test and the sphere test both round. A hit the sphere test reports lies
// within a few ulps of 4 (about 2e-6) of the float sphere, even for grazing rays, because
// the robust test measures the miss distance directly. A point at least `pad` inside every
// face of a box is entered at least pad / |d| >= pad after the slab's entry and left as
// long before its exit, while the slab's distances carry at most three roundings (origin
// subtraction, reciprocal, product): a few ulps of the distances that matter (below 8 once
// far rays are rebased). So the slab test keeps every box whose sphere the test could hit.
BuildBox conservative_box(const LeafSphere& sphere, const Radii& radius) {
    const double r = radius[sphere.depth()];
    const double pad = r * (1.0 + 0x1p-14) + 0x1p-16;
    const glm::dvec3 c(sphere.center);
    const auto down = [](double v) { return std::nextafter(static_cast<float>(v), -INFINITY); };
    const auto up = [](double v) { return std::nextafter(static_cast<float>(v), INFINITY); };
    return {{down(c.x - pad), down(c.y - pad), down(c.z - pad)},
            {up(c.x + pad), up(c.y + pad), up(c.z + pad)}};
}

BuiltFlake build_flake_bvh(const FlakeLayout& layout, const BvhBuildSettings& settings) {
    const int level = layout.level();
    if (level > kMaxBvhLevel)
        throw std::invalid_argument("the bvh backends take levels 1 to " +
                                    std::to_string(kMaxBvhLevel));
    BuiltFlake out;
    for (int d = 0; d < level; ++d)
        out.radius[static_cast<std::size_t>(d)] = static_cast<float>(layout.depth(d).radius);
    out.by_id.resize(layout.sphere_count());
    LeafSphere* spheres = out.by_id.data();
    generate_flake(layout, [&](const FlakeNode& n) {
        spheres[n.index] =
            LeafSphere{glm::vec3(n.center),
                       static_cast<std::uint32_t>(n.index) | static_cast<std::uint32_t>(n.depth)
                                                                 << LeafSphere::kDepthShift};
    });
    out.tree = build_bvh_with_embree(
        out.by_id.size(),
        [&](std::uint32_t id) { return conservative_box(spheres[id], out.radius); }, settings);
    return out;
}

}  // namespace sphereflake::bvh
