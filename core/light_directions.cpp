#include "core/light_directions.h"

#include <cmath>

namespace sphereflake {
namespace {

/// toward_light() on plain arrays, so that the compiler knows none of them overlap.
[[gnu::always_inline]] inline void toward_light_arrays(
    double Lx, double Ly, double Lz, const double* __restrict px, const double* __restrict py,
    const double* __restrict pz, const double* __restrict nx, const double* __restrict ny,
    const double* __restrict nz, const double* __restrict rx, const double* __restrict ry,
    const double* __restrict rz, std::size_t n, double* __restrict distance,
    double* __restrict lx, double* __restrict ly, double* __restrict lz,
    double* __restrict n_dot_l, double* __restrict r_dot_l) {
    for (std::size_t h = 0; h < n; ++h) {
        const double tx = Lx - px[h], ty = Ly - py[h], tz = Lz - pz[h];
        const double d = std::sqrt(tx * tx + ty * ty + tz * tz);
        const double inverse = 1.0 / d;
        const double x = tx * inverse, y = ty * inverse, z = tz * inverse;
        distance[h] = d, lx[h] = x, ly[h] = y, lz[h] = z;
        n_dot_l[h] = nx[h] * x + ny[h] * y + nz[h] * z;
        r_dot_l[h] = rx[h] * x + ry[h] * y + rz[h] * z;
    }
}

}  // namespace

// One variant per ISA, chosen at load time: the square root and the division dominate this
// loop, and AVX-512 takes eight of each per instruction where SSE2 takes two. IEEE-754
// gives every width the same correctly rounded results, and contraction is off, so the
// variants agree bit for bit.
__attribute__((target_clones("avx512f", "avx2", "default"))) void toward_light(
    const glm::dvec3& light, const LitPoints& p, std::size_t n, TowardLight& out) {
    toward_light_arrays(light.x, light.y, light.z, p.px.data(), p.py.data(), p.pz.data(),
                        p.nx.data(), p.ny.data(), p.nz.data(), p.rx.data(), p.ry.data(),
                        p.rz.data(), n, out.distance.data(), out.lx.data(), out.ly.data(),
                        out.lz.data(), out.n_dot_l.data(), out.r_dot_l.data());
}

}  // namespace sphereflake
