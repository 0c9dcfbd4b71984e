// SPD's balls scene (docs/scene.md): every float layout gives bruteforce's picture to the
// bit on it, at every ISA and walk; skiparray-2005 gives bruteforce-2005's; the picture does
// not depend on the thread count; the rays are counted as SPD counts them.

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "backends/registry.h"
#include "core/scene_renderer.h"
#include "core/seeded_random.h"
#include "core/surface_shading.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

RenderResult render_balls(const std::string& spec, int level, const View& view) {
    const Scene& scene = scene_balls();
    return render_scene(*test::build_backend(spec, level, scene.placement), scene, view);
}

void expect_same_picture(const Image& want, const Image& got, const std::string& what) {
    ASSERT_EQ(want.channels, 3);
    ASSERT_EQ(want.mean.size(), got.mean.size()) << what;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < want.mean.size(); ++i) differing += want.mean[i] != got.mean[i];
    EXPECT_EQ(differing, 0u) << what << ": channels that differ";
}

class BallsEveryOracleBackend : public testing::TestWithParam<std::string> {};

// Reflections carry the incoherent rays: every variant meets them (walk=auto puts them on
// packets that split into single walks, walk=single and walk=packet force one walk).
TEST_P(BallsEveryOracleBackend, RendersItsOraclesPictureToTheBit) {
    const BackendInfo& info = *find_backend(GetParam());
    std::vector<std::string> specs = test::variant_specs(info.key);
    specs.push_back(info.key);
    const View view{72, 64, 1};
    for (int level : {2, 4}) {
        const Image want = render_balls(info.oracle, level, view).image;
        for (const std::string& spec : specs)
            expect_same_picture(want, render_balls(spec, level, view).image,
                                spec + " level " + std::to_string(level));
    }
}

std::vector<std::string> keys_with_exact_oracles() {
    std::vector<std::string> keys;
    for (const BackendInfo& info : backend_registry())
        if (!info.oracle.empty()) keys.push_back(info.key);
    return keys;
}

INSTANTIATE_TEST_SUITE_P(Registry, BallsEveryOracleBackend,
                         testing::ValuesIn(keys_with_exact_oracles()), [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

TEST(BallsScene, OneAndTwoThreadsGiveIdenticalPictures) {
    const View view{80, 72, 1};
    const auto backend = test::build_backend("flake-wide", 4, Placement::kSpd);
    Image one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render_scene(*backend, scene_balls(), view).image;
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = render_scene(*backend, scene_balls(), view).image;
    }
    expect_same_picture(one, two, "two threads");
}

// The renderer unrolls its light loop for the balls scene's three lights and takes a general
// loop for any other number (core/scene_renderer.cpp). A fourth light at the root's centre,
// inside the root sphere, is hidden from every point (each shadow ray toward it meets the
// root first, or leaves the root's own surface facing away), so through the general loop the
// picture must be the unrolled loop's to the bit; and a visible fourth light must count.
TEST(BallsScene, TheGeneralLightLoopGivesTheUnrolledOnesPicture) {
    const View view{96, 80, 1};
    for (int level : {3, 4}) {
        const auto backend = test::build_backend("flake-wide", level, Placement::kSpd);
        const auto with_fourth_light = [&](const glm::dvec3& fourth) {
            const std::vector<glm::dvec3> lights = {scene_balls().lights[0],
                                                    scene_balls().lights[1],
                                                    scene_balls().lights[2], fourth};
            Scene scene = scene_balls();
            scene.lights = lights;
            return render_scene(*backend, scene, view).image;
        };
        const Image three = render_scene(*backend, scene_balls(), view).image;
        expect_same_picture(three, with_fourth_light(glm::dvec3(0.0)),
                            "level " + std::to_string(level));
        EXPECT_NE(three.mean, with_fourth_light({-3.0, 2.0, 4.0}).mean) << "level " << level;
    }
}

// A tile's inner pixels are summed when it is traced, those on the tiles' last rows and
// columns after every tile (48 corners a side, so pixel rows and columns 47, 95, ...). Every
// pixel is lit or the sky, never black, so a pixel neither pass wrote would be all zeros.
TEST(BallsScene, EveryPixelIsWrittenOnEitherSideOfTheTilesBorders) {
    const View view{97, 70, 1};
    const Image image = render_balls("flake-wide", 3, view).image;
    ASSERT_EQ(image.mean.size(), std::size_t{97} * 70 * 3);
    for (std::size_t p = 0; p < image.mean.size(); p += 3)
        EXPECT_GT(image.mean[p] + image.mean[p + 1] + image.mean[p + 2], 0.0)
            << "pixel " << p / 3 % 97 << ", " << p / 3 / 97;
}

// The shading loop skips the floor's test for a sphere hit that above_floor() puts above the
// floor: it may only do so where that test would not have put the floor first. Rays that
// cross the floor's plane, from origins at the balls scene's scale and far beyond it, with
// points a few units in the last place either side of the computed crossing, and from 1e-15
// to 1e-3 of t before it.
TEST(BallsScene, TheFloorTestIsSkippedOnlyWhereTheFloorIsNotFirst) {
    SeededRandom random(20261222);
    const Floor floor{-0.5, 1e12, scene_balls().sphere_surface};  // no edge within reach
    std::size_t skipped = 0;
    for (int i = 0; i < 100'000; ++i) {
        const double scale = std::pow(10.0, random.uniform(-1, 4));
        const glm::dvec3 origin(random.uniform(-scale, scale), random.uniform(-scale, scale),
                                floor.height + scale * random.uniform(1e-3, 1));
        glm::dvec3 d = random.unit_vector();
        if (d.z > -1e-3) d.z = -1e-3 - std::abs(d.z);
        const Ray ray{origin, normalize(d)};
        const double t_floor = floor_t(ray, floor);
        ASSERT_LT(t_floor, kInfinity);
        double t = t_floor;
        const int ulps = static_cast<int>(random.below(17)) - 8;
        for (int u = 0; u < std::abs(ulps); ++u)
            t = std::nextafter(t, ulps < 0 ? 0.0 : kInfinity);
        if (i % 2) t -= t * std::pow(10.0, random.uniform(-15, -3));
        if (above_floor(ray, t, floor)) {
            ++skipped;
            EXPECT_GE(t_floor, t) << "origin z " << origin.z << ", " << ulps << " ulps";
        }
    }
    EXPECT_GT(skipped, 30'000u);  // the skip is taken for many of them
}

// SPD-BALLS.md's table for SF 4 (level 5) at 512 x 512, and its "within about 10%".
TEST(BallsScene, CountsRaysAsSpdsTableDoes) {
    const RenderResult r = render_balls("flake-wide", 5, View{512, 512, 1});
    const RayCounts& c = r.stats.counts;
    EXPECT_EQ(c.eye(), 513u * 513u);
    EXPECT_EQ(c.eye_hits(), 513u * 513u);  // the floor fills the view: no background
    EXPECT_NEAR(double(c.reflected()), 175095, 0.1 * 175095);
    EXPECT_NEAR(double(c.shadow_total()), 954368, 0.1 * 954368);
    EXPECT_EQ(r.stats.rays(), c.eye() + c.reflected() + c.shadow_total());
    // Reflections stop at depth 5, the eye ray being depth 1.
    EXPECT_GT(c.traced[5], 0u);
    EXPECT_EQ(c.traced[6], 0u);
}

// Every phase of a render takes time, and together they are the tiles' threads' time: no more
// than the threads' share of the render (1% over for the counter's rate, which is measured
// against the clock over the render itself), and most of it (the rest is the sums of the
// pixels on the tiles' borders). The 2005 tracer has no phases.
TEST(BallsScene, PhasesAddUpToTheThreadsTime) {
    const RenderResult r = render_balls("flake-wide", 4, View{128, 128, 1});
    const PhaseSeconds& p = r.stats.phases;
    for (const double seconds :
         {p.eye, p.reflected, p.shadow_from_spheres, p.shadow_from_floor, p.renderer})
        EXPECT_GT(seconds, 0.0);
    const int threads = tbb::this_task_arena::max_concurrency();
    EXPECT_LE(p.total(), 1.01 * threads * r.stats.render_seconds);
    EXPECT_GT(p.total(), 0.5 * r.stats.render_seconds);
    const auto backend = test::build_backend("flake-wide", 3);
    EXPECT_EQ(render(*backend, View{32, 32, 1}).stats.phases.total(), 0.0);
}

}  // namespace
}  // namespace sphereflake
