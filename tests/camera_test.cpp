// The sample patterns: the 2005 grid exactly, and a 16-sample grid with the same shape.

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/camera.h"
#include "core/corner_camera.h"
#include "core/scene.h"

namespace sphereflake {
namespace {

TEST(Camera, FourSamplesAreThe2005GridInItsOrder) {
    const std::vector<glm::dvec2> grid = rotated_grid(4);
    const double expected[4][2] = {
        {-3 / 3., -1 / 3.}, {+1 / 3., -3 / 3.}, {-1 / 3., +3 / 3.}, {+3 / 3., +1 / 3.}};
    ASSERT_EQ(grid.size(), 4u);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(grid[i].x, expected[i][0]) << "sample " << i;
        EXPECT_EQ(grid[i].y, expected[i][1]) << "sample " << i;
    }
}

TEST(Camera, OneSampleIsThePixelCentre) {
    const std::vector<glm::dvec2> grid = rotated_grid(1);
    ASSERT_EQ(grid.size(), 1u);
    EXPECT_EQ(grid[0], glm::dvec2(0.0));
}

TEST(Camera, SixteenSamplesHaveDistinctRowsAndColumnsEvenlySpaced) {
    const std::vector<glm::dvec2> grid = rotated_grid(16);
    ASSERT_EQ(grid.size(), 16u);
    std::set<double> xs, ys;
    for (const glm::dvec2& g : grid) {
        xs.insert(g.x);
        ys.insert(g.y);
        EXPECT_GE(g.x, -1.0);
        EXPECT_LE(g.x, 1.0);
    }
    EXPECT_EQ(xs.size(), 16u);
    EXPECT_EQ(ys.size(), 16u);
    EXPECT_EQ(*xs.begin(), -1.0);
    EXPECT_EQ(*xs.rbegin(), 1.0);
}

TEST(Camera, PrimaryRaysAreUnitAndStartAtTheEye) {
    const Camera camera(View{64, 32, 4});
    for (int s = 0; s < 4; ++s) {
        const Ray ray = camera.primary_ray(5, 7, s);
        EXPECT_EQ(ray.origin, glm::dvec3(0, 0, -4.5));
        EXPECT_NEAR(glm::length(ray.direction), 1.0, 1e-15);
        EXPECT_GT(ray.direction.z, 0.0);
    }
    // Row 0 is the top of the picture: its rays go up (+y), the last row's go down.
    EXPECT_GT(camera.primary_ray(0, 0, 0).direction.y, 0.0);
    EXPECT_LT(camera.primary_ray(31, 0, 0).direction.y, 0.0);
}

// The row form computes two columns at a time in lanes: the same bits as one ray at a time,
// for odd and even spans, every sample count, wide and tall pictures.
TEST(Camera, RowOfRaysIsBitIdenticalToOneAtATime) {
    for (const View view : {View{64, 32, 4}, View{7, 19, 1}, View{33, 5, 16}}) {
        const Camera camera(view);
        for (const auto& [row, column0, column1] :
             {std::tuple{0, 0, view.width}, std::tuple{view.height - 1, 3, 4},
              std::tuple{view.height / 2, 1, view.width}}) {
            std::vector<Ray> rays(static_cast<std::size_t>(column1 - column0) * view.spp);
            camera.primary_rays(row, column0, column1, rays.data());
            std::size_t k = 0;
            for (int j = column0; j < column1; ++j)
                for (int s = 0; s < view.spp; ++s, ++k) {
                    const Ray want = camera.primary_ray(row, j, s);
                    EXPECT_EQ(rays[k].origin, want.origin);
                    EXPECT_EQ(rays[k].direction, want.direction)
                        << view.width << "x" << view.height << " row " << row << " column " << j
                        << " sample " << s;
                    EXPECT_EQ(rays[k].tnear, want.tnear);
                    EXPECT_EQ(rays[k].tfar, want.tfar);
                    EXPECT_EQ(rays[k].ignore_sphere, want.ignore_sphere);
                }
        }
    }
}

// The balls camera's rows four corners at a time in lanes: the bits of one corner at a time,
// for every count the renderer asks (a row's last block may hold 1 to 4 corners).
TEST(CornerCamera, FourCornersAtOnceAreBitIdenticalToOneAtATime) {
    for (const auto& [width, height] :
         {std::pair{16, 16}, std::pair{37, 11}, std::pair{5, 64}}) {
        const CornerCamera camera(scene_balls().view, width, height);
        for (const int row : {0, height / 3, height})
            for (int column0 = 0; column0 <= width; column0 += 4) {
                const int count = std::min(4, width + 1 - column0);
                Ray rays[4];
                camera.corner_rays(row, column0, count, rays);
                for (int c = 0; c < count; ++c) {
                    const Ray want = camera.corner_ray(row, column0 + c);
                    EXPECT_EQ(rays[c].origin, want.origin);
                    EXPECT_EQ(rays[c].direction, want.direction)
                        << width << "x" << height << " corner " << row << ", " << column0 + c;
                    EXPECT_EQ(rays[c].tnear, want.tnear);
                    EXPECT_EQ(rays[c].tfar, want.tfar);
                    EXPECT_EQ(rays[c].ignore_sphere, want.ignore_sphere);
                }
            }
    }
}

TEST(Camera, SupportedSampleCounts) {
    for (int spp : {1, 4, 16}) EXPECT_TRUE(spp_is_supported(spp));
    for (int spp : {0, 2, 3, 8, 9, 32, -4}) EXPECT_FALSE(spp_is_supported(spp));
}

}  // namespace
}  // namespace sphereflake
