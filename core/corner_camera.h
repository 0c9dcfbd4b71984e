#pragma once
// SPD's camera (NFF's view block): rays from the eye through the corners of the pixels, a
// W x H image tracing (W + 1) x (H + 1) of them (SPD-BALLS.md, "How SPD counts rays").

#include <glm/vec3.hpp>

#include "core/ray.h"
#include "core/scene.h"

namespace sphereflake {

/// NFF's angle is the full angle between the centres of the top and bottom rows of pixels;
/// pixels are square. So with pitch p = 2 tan(angle / 2) / (H - 1) on the image plane one
/// unit from the eye, corner (row i, column j), i in [0, H], j in [0, W], lies at
/// ((j - W / 2) p, (H / 2 - i) p) along the view's right and up vectors.
class CornerCamera {
  public:
    CornerCamera(const SceneView& view, int width, int height);

    /// The ray through corner (row i, column j); tnear is NFF's hither.
    Ray corner_ray(int i, int j) const;

    /// The rays through corners (i, j) to (i, j + count - 1), count at most 4, into out: the
    /// bits corner_ray() gives, with the four square roots and divisions done at once.
    void corner_rays(int i, int j, int count, Ray* out) const;

  private:
    glm::dvec3 eye_, forward_, right_, up_;
    double pitch_, half_width_, half_height_, hither_;
};

}  // namespace sphereflake
