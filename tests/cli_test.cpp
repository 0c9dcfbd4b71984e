// The command line as a user meets it: exit codes, one-line errors, files left alone.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/info.h>
#include <nlohmann/json.hpp>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::line_count;
using test::read_text;
using test::run_cli;

class CliTest : public testing::Test {
  protected:
    void SetUp() override { dir_ = test::make_temp_dir(); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

struct BadInput {
    std::vector<std::string> args;
    std::string must_mention;  ///< the flag (or value) the one-line message names
};

const BadInput kBadInputs[] = {
    {{"--level", "0"}, "--level"},
    {{"--level", "-3"}, "--level"},
    {{"--level", "six"}, "--level"},
    {{"--level", "12"}, "--level"},
    {{"--level", "6", "--backend", "bruteforce"}, "--level"},
    {{"--size", "0"}, "--size"},
    {{"--size", "-64"}, "--size"},
    {{"--size", "big"}, "--size"},
    {{"--size", "65537"}, "--size"},
    {{"--size", "64x0"}, "--size"},
    {{"--size", "64x"}, "--size"},
    {{"--spp", "2"}, "--spp"},
    {{"--spp", "0"}, "--spp"},
    {{"--spp", "many"}, "--spp"},
    {{"--backend", "nope"}, "skiparray-2005"},  // lists the known keys
    {{"--threads", "-1"}, "--threads"},
    {{"--threads", "two"}, "--threads"},
    {{"-o", "no/such/dir/out.png"}, "no/such/dir"},
    {{"-o", "out.bmp2"}, ".png"},  // lists the known extensions
    {{"-o", "out"}, ".png"},
    {{"--stats", "no/such/dir/s.json"}, "--stats"},
    {{"--frobnicate"}, "--frobnicate"},
    {{"--scene", "spd"}, "2005, balls"},  // lists the scenes
    {{"--scene", ""}, "--scene"},
    {{"--scene", "balls", "--spp", "4"}, "--spp"},
    {{"--scene", "balls", "-o", "b.pgm"}, ".pgm"},
    {{"--scene", "balls", "--heatmap", "nodes"}, "--heatmap"},
    {{"--scene", "balls", "--level", "6", "--backend", "bruteforce"}, "--level"},
};

TEST_F(CliTest, EveryBadInputIsOneLineExitTwoAndWritesNothing) {
    const fs::path existing = dir_ / "flake.png";
    for (const BadInput& bad : kBadInputs) {
        { std::ofstream(existing) << "precious"; }
        std::vector<std::string> args = {"render", "--level", "2", "--size", "16"};
        args.insert(args.end(), bad.args.begin(), bad.args.end());
        const CliRun run = run_cli(dir_, args);
        std::string what;
        for (const auto& a : bad.args) what += a + " ";
        EXPECT_EQ(run.exit_code, 2) << what << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << what << run.err;
        EXPECT_NE(run.err.find(bad.must_mention), std::string::npos) << what << run.err;
        EXPECT_EQ(run.out, "") << what;
        EXPECT_EQ(read_text(existing), "precious") << what;
        EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1)
            << what << ": something was written";
    }
}

TEST_F(CliTest, MemoryGuardRefusesWithBothNumbersAndExitThree) {
    const CliRun run =
        run_cli(dir_, {"render", "--level", "11", "--backend", "skiparray-2005"});
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_EQ(line_count(run.err), 1u) << run.err;
    EXPECT_NE(run.err.find("needs about"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("available"), std::string::npos) << run.err;
    EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(CliTest, ThreadsReportedAreThoseThatRan) {
    // More threads than cores run on all cores, and say so.
    const int cores = tbb::info::default_concurrency();
    const CliRun many = run_cli(dir_, {"render", "--level", "2", "--size", "8", "--threads",
                                       std::to_string(cores + 6), "--stats", "s.json"});
    ASSERT_EQ(many.exit_code, 0) << many.err;
    EXPECT_EQ(nlohmann::json::parse(read_text(dir_ / "s.json"))["threads"], cores);
    const std::string ran = std::to_string(cores) + (cores == 1 ? " thread\n" : " threads\n");
    EXPECT_NE(many.out.find(ran), std::string::npos) << many.out;

    const CliRun one =
        run_cli(dir_, {"render", "--level", "2", "--size", "8", "--threads", "1"});
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_NE(one.out.find(", 1 thread\n"), std::string::npos) << one.out;
}

// The balls scene: its defaults (level 5 here taken as 3, 512 x 512 here 40 x 24), a colour
// picture, and the rays by kind in the summary and the JSON.
TEST_F(CliTest, BallsSceneRendersColourAndCountsRaysByKind) {
    const CliRun run = run_cli(dir_, {"render", "--scene", "balls", "--level", "3", "--size",
                                      "40x24", "-o", "b.png", "--stats", "s.json", "--count"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("scene balls"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("reflected"), std::string::npos) << run.out;
    int width = 0, height = 0;
    const PixelFile picture = read_pixel_file((dir_ / "b.png").string());
    EXPECT_EQ(picture.channels, 3);
    width = picture.width, height = picture.height;
    EXPECT_EQ(width, 40);
    EXPECT_EQ(height, 24);
    const auto stats = nlohmann::json::parse(read_text(dir_ / "s.json"));
    EXPECT_EQ(stats["scene"], "balls");
    const auto& rays = stats["rays_by_kind"];
    EXPECT_EQ(rays["eye"], 41 * 25);
    EXPECT_EQ(stats["primary_rays"], 41 * 25);
    EXPECT_GT(rays["reflected"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(rays["by_depth"].size(), 5u);
    EXPECT_NE(run.out.find("(thread-seconds)"), std::string::npos) << run.out;
    for (const char* phase :
         {"eye", "reflected", "shadow_from_spheres", "shadow_from_floor", "renderer"})
        EXPECT_GE(stats["phase_thread_seconds"][phase].get<double>(), 0.0) << phase;
    // --count walks exactly the rays the render traced: eye, reflected and shadow.
    EXPECT_EQ(stats["counts"]["rays"], stats["rays"]);
    EXPECT_GT(stats["counts"]["nodes_per_ray"].get<double>(), 0);
    EXPECT_EQ(stats["rays"].get<std::uint64_t>(), rays["eye"].get<std::uint64_t>() +
                                                      rays["reflected"].get<std::uint64_t>() +
                                                      rays["shadow"].get<std::uint64_t>());
    // The default level and size are the scene's: SPD's SF 4 at 512 x 512.
    const CliRun info = run_cli(dir_, {"info", "--scene", "balls"});
    EXPECT_EQ(info.out.rfind("scene balls, level 5: 7,381 spheres", 0), 0u) << info.out;
}

TEST_F(CliTest, RenderWritesImageSummaryAndStats) {
    const CliRun run =
        run_cli(dir_, {"render", "--level", "3", "--size", "48x32", "--spp", "16", "--threads",
                       "2", "-o", "f.exr", "--stats", "s.json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::exists(dir_ / "f.exr"));
    for (const char* word : {"spheres", "memory", "build", "render", "rays", "Mrays/s"})
        EXPECT_NE(run.out.find(word), std::string::npos) << word << " missing in\n" << run.out;
    const auto stats = nlohmann::json::parse(read_text(dir_ / "s.json"));
    for (const char* field :
         {"backend", "level", "spheres", "width", "height", "spp", "threads", "build_seconds",
          "render_seconds", "primary_rays", "shadow_rays", "rays", "mrays_per_second",
          "memory_bytes", "bytes_per_sphere"})
        EXPECT_TRUE(stats.contains(field)) << field;
    EXPECT_FALSE(stats.contains("phase_thread_seconds"));  // the 2005 tracer has no phases
    EXPECT_EQ(stats["backend"], kDefaultBackend);
    EXPECT_EQ(stats["isa"], isa_name(best_isa()));
    EXPECT_EQ(stats["spheres"], 91);
    EXPECT_EQ(stats["width"], 48);
    EXPECT_EQ(stats["height"], 32);
    EXPECT_EQ(stats["spp"], 16);
    EXPECT_EQ(stats["threads"], std::min(2, tbb::info::default_concurrency()));
    EXPECT_EQ(stats["primary_rays"], 48 * 32 * 16);
    EXPECT_EQ(
        stats["rays"].get<std::uint64_t>(),
        stats["primary_rays"].get<std::uint64_t>() + stats["shadow_rays"].get<std::uint64_t>());
    // The default flake-wide at level 3: 10 families of 108 bytes for 91 spheres.
    EXPECT_DOUBLE_EQ(stats["bytes_per_sphere"].get<double>(), 10 * 108.0 / 91);
}

// Every JSON the program writes says which document it is and which program wrote it
// (docs/json.md), and compare's says its threads and each backend's ISA.
TEST_F(CliTest, EveryJsonCarriesItsSchemaProgramThreadsAndIsa) {
    const auto identity_of = [](const nlohmann::json& j, const std::string& schema) {
        EXPECT_EQ(j["schema"], schema);
        EXPECT_EQ(j["program"], "sphereflake");
        EXPECT_EQ(j["version"], SPHEREFLAKE_VERSION_TEXT);
        EXPECT_FALSE(j["commit"].get<std::string>().empty());
    };
    ASSERT_EQ(run_cli(dir_, {"render", "--level", "3", "--size", "16", "--backend",
                             "embree-user", "-o", "a.png", "--stats", "s.json"})
                  .exit_code,
              0);
    const auto stats = nlohmann::json::parse(read_text(dir_ / "s.json"));
    identity_of(stats, "sphereflake.render-stats/1");
    EXPECT_EQ(stats["isa"], "embree");
    // First, so that a reader meets it before the rest.
    EXPECT_EQ(nlohmann::ordered_json::parse(read_text(dir_ / "s.json")).begin().key(),
              "schema");
    const CliRun compare =
        run_cli(dir_, {"compare", "--level", "3", "--size", "16", "--spp", "1", "--threads",
                       "1", "--backends", "skiparray,skiparray-2005", "--json", "c.json"});
    ASSERT_LE(compare.exit_code, 1) << compare.err;
    const auto table = nlohmann::json::parse(read_text(dir_ / "c.json"));
    identity_of(table, "sphereflake.compare/1");
    EXPECT_EQ(table["threads"], 1);
    EXPECT_EQ(table["backends"][0]["isa"], isa_name(best_isa()));
    EXPECT_EQ(table["backends"][1]["isa"], "build");
}

// compare's JSON says what render --stats says of each render: the rays by kind, the same
// for every backend of one view, and on the balls scene where the time went.
TEST_F(CliTest, CompareJsonHasEachRendersRaysAndPhases) {
    const CliRun balls =
        run_cli(dir_, {"compare", "--scene", "balls", "--level", "3", "--size", "16",
                       "--backends", "flake-wide,skiparray", "--json", "b.json"});
    ASSERT_EQ(balls.exit_code, 0) << balls.err;
    const auto table = nlohmann::json::parse(read_text(dir_ / "b.json"));
    ASSERT_EQ(table["backends"].size(), 2u);
    for (const auto& entry : table["backends"]) {
        EXPECT_EQ(entry["rays_by_kind"], table["backends"][0]["rays_by_kind"]);
        EXPECT_EQ(entry["rays_by_kind"]["eye"], 17 * 17);  // the pixel corners
        EXPECT_GT(entry["phase_thread_seconds"]["eye"].get<double>(), 0.0);
        EXPECT_GT(entry["phase_thread_seconds"]["renderer"].get<double>(), 0.0);
    }
    const CliRun classic =
        run_cli(dir_, {"compare", "--level", "3", "--size", "16", "--spp", "1", "--backends",
                       "flake-wide,skiparray", "--json", "c.json"});
    ASSERT_EQ(classic.exit_code, 0) << classic.err;
    const auto entry = nlohmann::json::parse(read_text(dir_ / "c.json"))["backends"][1];
    EXPECT_EQ(entry["rays_by_kind"]["eye"], 16 * 16);
    EXPECT_FALSE(entry.contains("phase_thread_seconds"));  // the 2005 tracer has no phases
}

TEST_F(CliTest, QuietPrintsNothing) {
    const CliRun run = run_cli(dir_, {"render", "--level", "2", "--size", "16", "--quiet"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err, "");  // stderr is not a terminal: no progress either
    EXPECT_TRUE(fs::exists(dir_ / "flake.png"));
}

TEST_F(CliTest, BackendsInfoHelpAndVersion) {
    const CliRun backends = run_cli(dir_, {"backends"});
    EXPECT_EQ(backends.exit_code, 0);
    for (const char* key : {"skiparray", "skiparray-2005", "bruteforce", "bruteforce-2005"})
        EXPECT_NE(backends.out.find(key), std::string::npos) << key;

    const CliRun info = run_cli(dir_, {"info", "--level", "9"});
    EXPECT_EQ(info.exit_code, 0);
    EXPECT_NE(info.out.find("48,427,561"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("3.2 GiB"), std::string::npos) << info.out;  // 72 B x 48.4 M

    EXPECT_EQ(run_cli(dir_, {"info", "--level", "0"}).exit_code, 2);
    const CliRun version = run_cli(dir_, {"--version"});
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_EQ(version.out.rfind("sphereflake ", 0), 0u) << version.out;
    const CliRun help = run_cli(dir_, {"render", "--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("--spp"), std::string::npos);
    EXPECT_EQ(run_cli(dir_, {}).exit_code, 2);
    EXPECT_EQ(run_cli(dir_, {"paint"}).exit_code, 2);
    EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace sphereflake
