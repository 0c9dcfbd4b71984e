// The Embree backends against the skip array: user geometry to the bit, built-in spheres
// within a measured tolerance.

#include <algorithm>

#include <gtest/gtest.h>

#include "backends/registry.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

std::size_t differing_pixels(const Image& a, const Image& b) {
    const auto pa = a.pixels_8bit(), pb = b.pixels_8bit();
    std::size_t n = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) n += pa[i] != pb[i];
    return n;
}

// One sphere test, one tie rule: the same picture to the last bit, at every level.
TEST(Embree, UserGeometryIsBitIdenticalToSkipArray) {
    for (int level = 1; level <= 8; ++level) {
        const View view{level <= 6 ? 160 : 96, level <= 6 ? 120 : 96, level == 8 ? 1 : 4};
        const Image ours = test::render_with("skiparray", level, view);
        const Image embree = test::render_with("embree-user", level, view);
        for (std::size_t i = 0; i < ours.mean.size(); ++i)
            ASSERT_EQ(ours.mean[i], embree.mean[i]) << "level " << level << " pixel " << i;
    }
}

// Embree's own sphere intersector is a different computation; measured at 512^2: see
// docs/reproducibility.md. Allowed: 0.1% of pixels.
TEST(Embree, BuiltInSpheresWithinATenthOfAPercentOfSkipArray) {
    for (int level = 4; level <= 6; ++level) {
        const View view{512, 512, 4};
        const Image ours = test::render_with("skiparray", level, view);
        const Image embree = test::render_with("embree-spheres", level, view);
        const std::size_t n = differing_pixels(ours, embree);
        std::printf("embree-spheres level %d: %zu of %zu pixels differ from skiparray\n", level,
                    n, ours.mean.size());
        EXPECT_LE(n, ours.mean.size() / 1000) << "level " << level;
    }
}

// embree-user's callbacks count the sphere tests they make, on every query path: at least
// one per hit, none for a ray that meets no sphere's box.
TEST(Embree, UserGeometryCountsItsSphereTests) {
    const std::vector<Ray> rays =
        test::random_rays(test::RayOrigins::kOutside, 500, 20261219, 4);
    const std::vector<Ray> away(1, Ray{{0, 0, 4}, {0, 0, 1}});
    for (const char* spec :
         {"embree-user:path=1", "embree-user:path=8", "embree-user:path=stream"}) {
        const auto backend = test::build_backend(spec, 4);
        std::vector<Hit> hits(rays.size());
        backend->intersect(rays, hits);
        const auto hit_count =
            std::count_if(hits.begin(), hits.end(), [](const Hit& h) { return h.hit(); });
        const auto counts = backend->count_traversal(rays, false);
        ASSERT_TRUE(counts.has_value()) << spec;
        EXPECT_FALSE(counts->walk_counted);
        EXPECT_EQ(counts->rays, rays.size());
        EXPECT_GE(counts->sphere_tests, std::uint64_t(hit_count)) << spec;
        EXPECT_LT(counts->sphere_tests, rays.size() * backend->stats().sphere_count) << spec;
        EXPECT_GT(backend->count_traversal(rays, true)->sphere_tests, 0u) << spec;
        EXPECT_EQ(backend->count_traversal(away, false)->sphere_tests, 0u) << spec;
    }
    EXPECT_FALSE(test::build_backend("embree-spheres", 3)->count_traversal(rays, false));
}

TEST(Embree, OptionsAreCheckedAndListed) {
    EXPECT_EQ(check_backend_spec("embree-user:quality=high,compact"), "");
    EXPECT_EQ(check_backend_spec("embree-spheres:quality=low,robust"), "");
    EXPECT_NE(check_backend_spec("embree-user:quality=best").find("quality=low|medium|high"),
              std::string::npos);
    EXPECT_NE(check_backend_spec("embree-user:fast").find("'fast'"), std::string::npos);
    EXPECT_NE(check_backend_spec("bruteforce:compact").find("takes no options"),
              std::string::npos);
    EXPECT_NE(check_backend_spec("embree-user:path=32").find("path=1|4|8|16|stream"),
              std::string::npos);
}

// Every build setting and every query path keeps the user geometry's picture: the sphere
// test is ours, whatever Embree's traversal. Built-in spheres keep theirs across paths.
TEST(Embree, EverySettingAndQueryPathKeepsThePicture) {
    const View view{96, 72, 4};
    const Image ours = test::render_with("skiparray", 5, view);
    for (const char* spec : {"embree-user:quality=low", "embree-user:quality=high,compact",
                             "embree-user:robust", "embree-user:path=4", "embree-user:path=8",
                             "embree-user:path=16", "embree-user:path=stream"})
        EXPECT_EQ(differing_pixels(ours, test::render_with(spec, 5, view)), 0u) << spec;
    const Image spheres = test::render_with("embree-spheres", 5, view);
    for (const char* spec : {"embree-spheres:path=4", "embree-spheres:path=8",
                             "embree-spheres:path=16", "embree-spheres:path=stream"})
        EXPECT_EQ(differing_pixels(spheres, test::render_with(spec, 5, view)), 0u) << spec;
}

}  // namespace
}  // namespace sphereflake
