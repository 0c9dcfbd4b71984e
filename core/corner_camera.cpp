#include "core/corner_camera.h"

#include <cmath>

#include "core/exact_math.h"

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

}  // namespace sphereflake
