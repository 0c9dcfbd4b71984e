// render --count, render --heatmap and compare --heatmap as a user runs them.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::read_text;
using test::run_cli;

class HeatmapCli : public testing::Test {
  protected:
    void SetUp() override { dir_ = test::make_temp_dir(); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(HeatmapCli, CountAddsTheWalksWorkToSummaryAndStats) {
    const CliRun run = run_cli(
        dir_, {"render", "--level", "4", "--size", "32", "--count", "--stats", "s.json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("nodes"), std::string::npos) << run.out;
    const auto counts = nlohmann::json::parse(read_text(dir_ / "s.json"))["counts"];
    const auto stats = nlohmann::json::parse(read_text(dir_ / "s.json"));
    // Every primary and shadow ray of the view was counted, each visiting some node.
    EXPECT_EQ(counts["rays"].get<std::uint64_t>(), stats["rays"].get<std::uint64_t>());
    EXPECT_GT(counts["nodes_per_ray"].get<double>(), 0.0);
    EXPECT_GT(counts["sphere_tests"].get<std::uint64_t>(), 0u);
}

TEST_F(HeatmapCli, RenderWritesTheCostPictureAndItsRawValues) {
    const CliRun run = run_cli(dir_, {"render", "--level", "4", "--size", "40x24", "--heatmap",
                                      "tests", "-o", "t.png"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ASSERT_TRUE(fs::exists(dir_ / "t.png"));
    const PixelFile raw = read_pixel_file((dir_ / "t.exr").string());
    EXPECT_EQ(raw.width, 40);
    EXPECT_EQ(raw.height, 24);
    EXPECT_FALSE(fs::exists(dir_ / "flake.png"));  // the picture replaces the image
    EXPECT_TRUE(test::temporaries_in(dir_).empty());

    // Without -o: heatmap-KIND.png. Cycles work for Embree too.
    ASSERT_EQ(run_cli(dir_, {"render", "--level", "3", "--size", "16", "--backend",
                             "embree-spheres", "--heatmap", "cycles"})
                  .exit_code,
              0);
    EXPECT_TRUE(fs::exists(dir_ / "heatmap-cycles.png"));
    EXPECT_TRUE(fs::exists(dir_ / "heatmap-cycles.exr"));
}

TEST_F(HeatmapCli, WhatCannotBeDrawnIsRefusedBeforeAnythingIsWritten) {
    const fs::path empty = dir_ / "empty";
    fs::create_directory(empty);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"render", "--backend", "embree-user", "--heatmap", "nodes"},
          {"render", "--backend", "embree-spheres", "--count"},
          {"render", "--backend", "embree-spheres", "--heatmap", "spheres"},
          {"render", "--heatmap", "time"},
          {"render", "--heatmap", "nodes", "--heatmap-scale", "sqrt"},
          {"render", "--heatmap-scale", "log"},
          {"render", "--heatmap", "nodes", "-o", "n.exr"}}) {
        const CliRun run = run_cli(empty, args);
        EXPECT_EQ(run.exit_code, 2) << args.back();
        EXPECT_EQ(test::line_count(run.err), 1u) << run.err;
        EXPECT_TRUE(fs::is_empty(empty)) << args.back();
    }
}

TEST_F(HeatmapCli, CompareDrawsEveryBackendThatHasTheKindOnOneScale) {
    const CliRun run = run_cli(
        dir_, {"compare", "--level", "4", "--size", "32", "--backends",
               "flake-wide,skiparray,embree-user", "--heatmap", "nodes", "--out-dir", "out"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::exists(dir_ / "out" / "flake-wide-heat-nodes.png"));
    EXPECT_TRUE(fs::exists(dir_ / "out" / "skiparray-heat-nodes.exr"));
    EXPECT_FALSE(fs::exists(dir_ / "out" / "embree-user-heat-nodes.png"));
    EXPECT_NE(run.out.find("no nodes picture for embree-user"), std::string::npos) << run.out;
    // All that were drawn, side by side on the stated scale.
    EXPECT_EQ(read_pixel_file((dir_ / "out" / "heat-nodes.png").string()).width, 2 * 32 + 8);
    EXPECT_NE(run.out.find("cost pictures on one scale (nodes per pixel, linear, 0 to "),
              std::string::npos)
        << run.out;
}

// embree-user's callbacks are the project's code: they count their sphere tests, and what
// Embree's walk does is said to be uncounted (null), not zero.
TEST_F(HeatmapCli, EmbreeUserCountsItsSphereTestsAndNotEmbreesWalk) {
    const CliRun run = run_cli(dir_, {"render", "--level", "4", "--size", "32", "--backend",
                                      "embree-user", "--count", "--stats", "s.json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("nodes and bound tests not counted"), std::string::npos) << run.out;
    const auto counts = nlohmann::json::parse(read_text(dir_ / "s.json"))["counts"];
    EXPECT_GT(counts["sphere_tests_per_ray"].get<double>(), 0.0);
    EXPECT_TRUE(counts["nodes"].is_null());
    EXPECT_TRUE(counts["bound_tests_per_ray"].is_null());

    const CliRun heat = run_cli(dir_, {"compare", "--level", "4", "--size", "32", "--backends",
                                       "flake-wide,bvh8,embree-user", "--heatmap", "spheres",
                                       "--heatmap-scale", "log", "--out-dir", "out"});
    ASSERT_EQ(heat.exit_code, 0) << heat.err;
    for (const char* key : {"flake-wide", "bvh8", "embree-user"})
        EXPECT_TRUE(fs::exists(dir_ / "out" / (std::string(key) + "-heat-spheres.exr"))) << key;
    EXPECT_NE(heat.out.find("sphere tests per pixel, log scale"), std::string::npos)
        << heat.out;
}

}  // namespace
}  // namespace sphereflake
