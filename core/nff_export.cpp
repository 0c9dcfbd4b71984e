#include "core/nff_export.h"

#include <cerrno>

#include "core/flake.h"
#include "core/shading.h"

namespace sphereflake {
namespace {

constexpr std::uint64_t kFixedLinesBound = 4096;
constexpr std::uint64_t kSphereLineBound = 2 + 4 * 14;  // "s " + 4 x (13 + separator)

/// Writes the spheres of a subtree in pre-order, as SPD's balls recurses.
struct SphereWriter {
    std::FILE* out;
    const FlakeLayout& layout;
    bool ok = true;

    void write(const glm::dvec3& center, const glm::dvec3& axis, int depth) {
        if (!ok) return;
        const FlakeDepth& here = layout.depth(depth);
        ok =
            std::fprintf(out, "s %g %g %g %g\n", center.x, center.y, center.z, here.radius) > 0;
        if (here.height == 1) return;
        for (const auto& child : detail::place_children(layout.placement(), center, axis,
                                                        layout.depth(depth + 1).distance))
            write(child.center, child.axis, depth + 1);
    }
};

bool print_surface(std::FILE* out, const Surface& s) {
    return std::fprintf(out, "f %g %g %g %g %g %g %g %g\n", s.colour.x, s.colour.y, s.colour.z,
                        s.kd, s.ks, s.shine, s.transmission, s.ior) > 0;
}

bool print_header(std::FILE* out, const Scene& scene) {
    const SceneView& v = scene.view;
    bool ok = std::fprintf(out, "b %g %g %g\n", scene.background.x, scene.background.y,
                           scene.background.z) > 0;
    if (!scene.corner_rays)
        ok = ok && std::fprintf(out,
                                "# the 2005 camera, as near as NFF says it: its pixel grid is "
                                "half a pixel off this view's axis\n") > 0;
    ok = ok && std::fprintf(out,
                            "v\nfrom %g %g %g\nat %g %g %g\nup %g %g %g\nangle %g\nhither "
                            "%g\nresolution %d %d\n",
                            v.from.x, v.from.y, v.from.z, v.at.x, v.at.y, v.at.z, v.up.x,
                            v.up.y, v.up.z, v.angle_degrees, v.hither, v.width, v.height) > 0;
    for (const glm::dvec3& l : scene.lights)
        ok = ok && std::fprintf(out, "l %g %g %g\n", l.x, l.y, l.z) > 0;
    if (scene.lights.empty()) {
        // NFF has positional lights only: the 2005 light, a direction, as one 1000 away.
        const glm::dvec3 l = light_direction() * -1000.0;
        ok = ok &&
             std::fprintf(out,
                          "# the 2005 light is directional (it travels along %g %g %g); NFF "
                          "has positional lights only, so it is placed 1000 away\n",
                          -l.x / 1000, -l.y / 1000, -l.z / 1000) > 0 &&
             std::fprintf(out, "l %g %g %g\n", l.x, l.y, l.z) > 0;
    }
    if (scene.floor) {
        const Floor& f = *scene.floor;
        ok = ok && print_surface(out, f.surface) &&
             std::fprintf(out, "p 4\n%g %g %g\n%g %g %g\n%g %g %g\n%g %g %g\n", f.half, f.half,
                          f.height, -f.half, f.half, f.height, -f.half, -f.half, f.height,
                          f.half, -f.half, f.height) > 0;
    }
    return ok && print_surface(out, scene.sphere_surface);
}

}  // namespace

std::uint64_t nff_size_bound(int level) {
    return kFixedLinesBound + flake_sphere_count(level) * kSphereLineBound;
}

bool write_nff(std::FILE* out, const Scene& scene, int level) {
    if (!print_header(out, scene)) return false;
    const FlakeLayout layout(level, scene.placement);
    SphereWriter spheres{out, layout};
    spheres.write(glm::dvec3(0.0), layout.root_axis(), 0);
    return spheres.ok;
}

}  // namespace sphereflake
