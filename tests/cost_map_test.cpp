// Cost pictures: work where the flake is, cycles for every backend, and files that hold
// what the map holds.

#include <algorithm>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/cost_image.h"
#include "core/cost_map.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

constexpr View kView{24, 16, 4};

TEST(CostMap, WorkIsWhereTheFlakeIs) {
    // A corner pixel's rays miss the flake's bound: each visits the root node alone, tests
    // its bounding sphere and no sphere. Pixels on the flake cost more.
    const auto backend = test::build_backend("skiparray", 4);
    const CostMap nodes = cost_map(*backend, kView, CostKind::kNodes);
    const CostMap tests = cost_map(*backend, kView, CostKind::kTests);
    EXPECT_EQ(nodes.value.front(), float(kView.spp));
    EXPECT_EQ(tests.value.front(), float(kView.spp));  // one bound test per ray
    const std::size_t centre = std::size_t(kView.height / 2) * kView.width + kView.width / 2;
    EXPECT_GT(nodes.value[centre], 4.0f * kView.spp);
    EXPECT_GT(tests.value[centre], 0.0f);
    EXPECT_EQ(nodes.max(), *std::max_element(nodes.value.begin(), nodes.value.end()));
}

TEST(CostMap, CyclesForEveryBackendWorkOnlyWhereCounted) {
    for (const char* key : {"skiparray", "embree-user", "embree-spheres"}) {
        const auto backend = test::build_backend(key, 3);
        const CostMap cycles = cost_map(*backend, kView, CostKind::kCycles);
        ASSERT_EQ(cycles.value.size(), std::size_t(kView.width * kView.height)) << key;
        EXPECT_GT(*std::min_element(cycles.value.begin(), cycles.value.end()), 0.0f) << key;
    }
    const auto embree = test::build_backend("embree-user", 3);
    EXPECT_FALSE(backend_has_cost(*embree, CostKind::kNodes));
    EXPECT_THROW(cost_map(*embree, kView, CostKind::kTests), std::invalid_argument);
    EXPECT_TRUE(backend_has_cost(*embree, CostKind::kSpheres));  // its callbacks count
    EXPECT_FALSE(
        backend_has_cost(*test::build_backend("embree-spheres", 3), CostKind::kSpheres));
    EXPECT_EQ(parse_cost_kind("nodes"), CostKind::kNodes);
    EXPECT_FALSE(parse_cost_kind("time").has_value());
}

TEST(CostMap, FilesHoldTheMapAndItsScale) {
    const auto backend = test::build_backend("skiparray", 4);
    const CostMap map = cost_map(*backend, kView, CostKind::kNodes);
    const std::filesystem::path dir = test::make_temp_dir();
    write_cost_exr(map, (dir / "c.exr").string());
    write_cost_png({&map, "skiparray"}, {2 * map.max(), false}, (dir / "c.png").string());

    OIIO::ImageBuf exr((dir / "c.exr").string());
    ASSERT_TRUE(exr.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << exr.geterror();
    ASSERT_EQ(exr.spec().width, kView.width);
    ASSERT_EQ(exr.spec().height, kView.height);
    std::vector<float> raw(map.value.size());
    exr.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, raw.data());
    EXPECT_EQ(raw, map.value);

    // The picture has a title band above it and a band below it for the scale; it says
    // its colours are sRGB.
    OIIO::ImageBuf png((dir / "c.png").string());
    ASSERT_TRUE(png.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << png.geterror();
    EXPECT_EQ(png.spec().nchannels, 3);
    EXPECT_EQ(png.spec().height, cost_png_height(map));
    EXPECT_GT(cost_png_height(map), kView.height + 40);
    EXPECT_EQ(png.spec().get_string_attribute("oiio:ColorSpace"), "sRGB");

    // Side by side: the panels' widths and the gaps between them.
    const CostPanel panels[] = {{&map, "a"}, {&map, "b"}};
    write_cost_mosaic(panels, {map.max(), true}, (dir / "m.png").string());
    OIIO::ImageBuf mosaic((dir / "m.png").string());
    ASSERT_TRUE(mosaic.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << mosaic.geterror();
    EXPECT_EQ(mosaic.spec().width, 2 * kView.width + 8);
    EXPECT_EQ(mosaic.spec().height, cost_png_height(map));
    std::filesystem::remove_all(dir);
}

// A log scale shows what a linear one leaves black: a value of 1% of the top lies at 0.01 of
// the linear ramp (black) and at log(2) / log(101) = 0.15 of the log one.
TEST(CostMap, ALogScaleKeepsSmallCostsVisible) {
    const CostMap map{8, 100, CostKind::kNodes, std::vector<float>(800, 1.0f)};
    const std::filesystem::path dir = test::make_temp_dir();
    const auto brightness = [&](bool log) {
        const std::string path = (dir / (log ? "log.png" : "linear.png")).string();
        write_cost_png({&map, ""}, {100, log}, path);
        OIIO::ImageBuf png(path);
        float rgb[3] = {};
        png.getpixel(4, cost_png_height(map) / 2, rgb);  // inside the map's rows
        return rgb[0] + rgb[1] + rgb[2];
    };
    EXPECT_GT(brightness(true), 3 * brightness(false) + 0.1f);
    std::filesystem::remove_all(dir);
    EXPECT_EQ(CostScale({100, false}).describe(map), "nodes per pixel, linear, 0 to 100");
    EXPECT_EQ(CostScale({100, true}).describe(map), "nodes per pixel, log scale, 0 to 100");
    EXPECT_EQ(parse_cost_scale("log"), true);
    EXPECT_EQ(parse_cost_scale("linear"), false);
    EXPECT_FALSE(parse_cost_scale("sqrt").has_value());
}

}  // namespace
}  // namespace sphereflake
