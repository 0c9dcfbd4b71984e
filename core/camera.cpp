#include "core/camera.h"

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

}  // namespace sphereflake
