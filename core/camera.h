#pragma once
// The 2005 camera and its rotated-grid supersampling, generalised to 1, 4 and 16 samples.

#include <algorithm>
#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/exact_math.h"
#include "core/ray.h"

namespace sphereflake {

/// What is rendered: image size and samples per pixel.
struct View {
    int width = 1024;
    int height = 1024;
    int spp = 4;
};

/// Sample counts the camera knows: 1 (pixel centre), 4 (the 2005 grid), 16 (its 4x4 kin).
bool spp_is_supported(int spp);

/// Sample positions inside a pixel, in the 2005 units: each coordinate in [-1, 1] spans one
/// pixel (the 2005 program halves them). For n x n samples the ranks are x = n a + b and
/// y = (n - 1) - a + n b for a, b in [0, n), sample a + n b, mapped to 2 rank / (n^2 - 1) - 1:
/// a grid rotated by atan(1/n) whose n^2 samples all have distinct rows and columns. For
/// n = 2 this gives exactly the 2005 grid (-1, -1/3), (1/3, -1), (-1/3, 1), (1, 1/3).
std::vector<glm::dvec2> rotated_grid(int spp);

/// Eye at (0, 0, -4.5) looking down +z; pixel (row i, column j) aims at
/// (j, (H - 1) - i, max(W, H)) plus the sample's offset (g * 0.5 - W / 2, g * 0.5 - H / 2, 0).
class Camera {
  public:
    explicit Camera(const View& view);

    const glm::dvec3& eye() const { return eye_; }
    /// Inline: the renderer asks for one per sample, and the call measured more than the
    /// arithmetic (docs/experiments.md).
    Ray primary_ray(int row, int column, int sample) const {
        const glm::dvec3 base(column, (view_.height - 1) - row,
                              std::max(view_.width, view_.height));
        return Ray{eye_, normalize(base + offsets_[static_cast<std::size_t>(sample)])};
    }

    /// primary_ray() for every sample of pixels [column0, column1) of `row`, written to
    /// `out` pixel by pixel, samples in order: the same operations two columns at a time in
    /// SIMD lanes, so the same bits (the per-sample square root and division measured as
    /// half of the renderer's own time at level 6).
    void primary_rays(int row, int column0, int column1, Ray* out) const;

  private:
    View view_;
    glm::dvec3 eye_{0.0, 0.0, -4.5};
    std::vector<glm::dvec3> offsets_;
};

}  // namespace sphereflake
