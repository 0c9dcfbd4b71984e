#include "core/corner_camera.h"

#include <cmath>

#include "core/exact_math.h"
#include "core/four_doubles.h"

namespace sphereflake {

CornerCamera::CornerCamera(const SceneView& view, int width, int height)
    : eye_(view.from),
      forward_(normalize(view.at - view.from)),
      right_(normalize(cross(forward_, view.up))),
      up_(cross(right_, forward_)),
      pitch_(2 * std::tan(view.angle_degrees * M_PI / 360) / (height > 1 ? height - 1 : 1)),
      half_width_(width / 2.0),
      half_height_(height / 2.0),
      hither_(view.hither) {}

Ray CornerCamera::corner_ray(int i, int j) const {
    const double x = (j - half_width_) * pitch_, y = (half_height_ - i) * pitch_;
    return Ray{eye_, normalize(forward_ + right_ * x + up_ * y), hither_};
}

void CornerCamera::corner_rays(int i, int j, int count, Ray* out) const {
    // corner_ray()'s expressions, lane by lane in the same order.
    const FourDoubles columns{double(j), double(j + 1), double(j + 2), double(j + 3)};
    const FourDoubles x = (columns - half_width_) * pitch_;
    const double y = (half_height_ - i) * pitch_;
    FourDoubles dx = forward_.x + right_.x * x + up_.x * y,
                dy = forward_.y + right_.y * x + up_.y * y,
                dz = forward_.z + right_.z * x + up_.z * y, length;
    normalize_lanes(dx, dy, dz, length);
    for (int lane = 0; lane < count; ++lane)
        out[lane] = Ray{eye_, {dx[lane], dy[lane], dz[lane]}, hither_};
}

}  // namespace sphereflake
