#include "core/camera.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>

#include "core/exact_math.h"

namespace sphereflake {

bool spp_is_supported(int spp) {
    return spp == 1 || spp == 4 || spp == 16;
}

std::vector<glm::dvec2> rotated_grid(int spp) {
    const int n = static_cast<int>(std::lround(std::sqrt(spp)));
    if (n == 1) return {glm::dvec2(0.0)};
    const double last = spp - 1;
    std::vector<glm::dvec2> grid;
    for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
            const int x_rank = n * a + b, y_rank = (n - 1) - a + n * b;
            // (2 rank - last) / last: -3/3, -1/3, 1/3, 3/3 for four samples, as in 2005.
            grid.emplace_back((2 * x_rank - last) / last, (2 * y_rank - last) / last);
        }
    return grid;
}

Camera::Camera(const View& view) : view_(view) {
    const double w = view.width, h = view.height;
    for (const glm::dvec2& g : rotated_grid(view.spp))
        offsets_.emplace_back(g.x * 0.5 - w / 2.0, g.y * 0.5 - h / 2.0, 0.0);
}

void Camera::primary_rays(int row, int column0, int column1, Ray* out) const {
    // Two columns per register (SSE2, the baseline every x86-64 build has).
    typedef double Pair __attribute__((vector_size(16)));
    const int spp = static_cast<int>(offsets_.size());
    const double y_base = (view_.height - 1) - row;
    const double z_base = std::max(view_.width, view_.height);
    const auto store = [&](Ray& ray, double x, double y, double z) {
        ray = Ray{eye_, {x, y, z}};
    };
    int j = column0;
    for (; j + 1 < column1; j += 2) {
        const Pair column{double(j), double(j + 1)};
        Ray* pixel = out + static_cast<std::ptrdiff_t>(j - column0) * spp;
        for (int s = 0; s < spp; ++s) {
            const glm::dvec3& offset = offsets_[static_cast<std::size_t>(s)];
            // normalize(base + offset) of core/exact_math.h: v * (1 / sqrt((x x + y y) + z z)).
            const Pair x = column + offset.x;
            const double y = y_base + offset.y, z = z_base + offset.z;
            const Pair length = reinterpret_cast<Pair>(
                _mm_sqrt_pd(reinterpret_cast<__m128d>((x * x + y * y) + z * z)));
            const Pair inverse = 1.0 / length;
            const Pair dx = x * inverse, dy = y * inverse, dz = z * inverse;
            store(pixel[s], dx[0], dy[0], dz[0]);
            store(pixel[spp + s], dx[1], dy[1], dz[1]);
        }
    }
    for (; j < column1; ++j)
        for (int s = 0; s < spp; ++s)
            out[static_cast<std::ptrdiff_t>(j - column0) * spp + s] = primary_ray(row, j, s);
}

}  // namespace sphereflake
