// Traces a fan of rays through the level-4 flake with two backends created by key, and
// checks that they name the same spheres at the same distances (both are exact against the
// same oracle). Exit 0 when they agree and some rays hit.

#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>

#include "backends/registry.h"

int main() {
    using namespace sphereflake;
    std::vector<Ray> rays;
    for (int i = 0; i < 32; ++i)
        for (int j = 0; j < 32; ++j) {
            const glm::dvec3 target(-1.5 + 3.0 * i / 31, -1.5 + 3.0 * j / 31, 0.0);
            const glm::dvec3 origin(0.2, 0.3, 5.0);
            rays.push_back(Ray{origin, glm::normalize(target - origin)});
        }
    std::vector<Hit> wide(rays.size()), user(rays.size());
    const auto a = create_backend("flake-wide"), b = create_backend("embree-user");
    a->build(4);
    b->build(4);
    a->intersect(rays, wide);
    b->intersect(rays, user);
    int hits = 0;
    for (std::size_t k = 0; k < rays.size(); ++k) {
        if (wide[k].sphere != user[k].sphere || wide[k].t != user[k].t) {
            std::printf("ray %zu: flake-wide and embree-user disagree\n", k);
            return 1;
        }
        hits += wide[k].hit();
    }
    std::printf("%d of %zu rays hit, the same spheres in both backends\n", hits, rays.size());
    return hits > 0 ? 0 : 1;
}
