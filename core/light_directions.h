#pragma once
// The balls renderer's per-light arithmetic for a whole generation of hits at once: each
// point's distance to a light, its unit direction toward it, and that direction's dot
// products with the normal and the reflected ray. Held a coordinate per array so that the
// compiler takes several points per instruction; the operations and their order are the
// scalar ones, so every lane's bits are the scalar code's (docs/scene.md, "How a frame is
// traced").

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace sphereflake {

/// A generation's hits: where each is, its unit normal, the viewing ray reflected.
struct LitPoints {
    std::vector<double> px, py, pz, nx, ny, nz, rx, ry, rz;

    void resize(std::size_t n) {
        for (auto* v : {&px, &py, &pz, &nx, &ny, &nz, &rx, &ry, &rz}) v->resize(n);
    }
    void set(std::size_t h, const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& r) {
        px[h] = p.x, py[h] = p.y, pz[h] = p.z, nx[h] = n.x, ny[h] = n.y, nz[h] = n.z;
        rx[h] = r.x, ry[h] = r.y, rz[h] = r.z;
    }
};

/// What each point sees of one light.
struct TowardLight {
    std::vector<double> distance;    ///< |light - p|
    std::vector<double> lx, ly, lz;  ///< (light - p) * (1 / distance)
    std::vector<double> n_dot_l, r_dot_l;

    void resize(std::size_t n) {
        for (auto* v : {&distance, &lx, &ly, &lz, &n_dot_l, &r_dot_l}) v->resize(n);
    }
};

/// Fills points [0, n) of `out` (sized for them) as the scalar form does:
/// to = light - p; distance = sqrt(dot(to, to)); l = to * (1 / distance); dot(n, l); dot(r, l).
void toward_light(const glm::dvec3& light, const LitPoints& points, std::size_t n,
                  TowardLight& out);

}  // namespace sphereflake
