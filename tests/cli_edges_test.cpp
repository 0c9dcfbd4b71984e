// The edges of the command line that a script meets: empty values, outputs nobody can read
// (a full standard output), a file system out of inodes or blocks, and messages that name
// what the user named, once.

#include <sys/mount.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::line_count;
using test::run_cli;

class CliEdges : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        write_image(Image(8, 8), (dir_ / "a.png").string());
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

const std::vector<std::string> kSmallRender = {"render", "--level", "2", "--size", "8"};
const std::vector<std::string> kSmallCompare = {"compare", "--level",    "1",        "--size",
                                                "8",       "--backends", "skiparray"};

std::vector<std::string> plus(std::vector<std::string> args,
                              const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

TEST_F(CliEdges, AnEmptyValueIsBadInputForEveryOptionThatTakesOne) {
    const std::vector<std::vector<std::string>> cases = {
        plus(kSmallRender, {"-o", ""}),
        plus(kSmallRender, {"--stats", ""}),
        plus(kSmallRender, {"--heatmap", ""}),
        plus(kSmallRender, {"--backend", ""}),
        plus(kSmallRender, {"--level", ""}),
        {"render", "--size", ""},
        plus(kSmallRender, {"--spp", ""}),
        plus(kSmallRender, {"--threads", ""}),
        plus(kSmallCompare, {"--json", ""}),
        plus(kSmallCompare, {"--out-dir", ""}),
        plus(kSmallCompare, {"--heatmap", ""}),
        {"compare", "--backends", ""},
        plus(kSmallCompare, {"--backend", ""}),
        plus(kSmallCompare, {"--fail", ""}),
        {"diff", "a.png", "a.png", "-o", ""},
        {"diff", "", "a.png"},
        {"diff", "a.png", ""},
        {"diff", "a.png", "a.png", "--fail", ""},
        {"info", "--level", ""},
    };
    for (const auto& args : cases) {
        std::string what;
        for (const std::string& a : args) what += "'" + a + "' ";
        const CliRun run = run_cli(dir_, args);
        EXPECT_EQ(run.exit_code, 2) << what << "\n" << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << what << "\n" << run.err;
        EXPECT_EQ(fs::exists(dir_ / "flake.png"), false) << what;
    }
}

TEST_F(CliEdges, AStandardOutputThatCannotBeWrittenIsAFailure) {
    // The verdict of a gate, a summary, a listing: lost output is never exit 0.
    const std::vector<std::vector<std::string>> cases = {
        plus(kSmallRender, {"-o", "o.png"}),
        {"diff", "a.png", "a.png"},
        {"backends"},
        {"info", "--level", "3"},
        {"--help"},
        {"render", "--help"},
        {"--version"},
    };
    for (const auto& args : cases) {
        const CliRun run = test::run_cli_with_stdout(dir_, args, "/dev/full");
        EXPECT_EQ(run.exit_code, 3) << args.front() << "\n" << run.err;
        EXPECT_NE(run.err.find("standard output"), std::string::npos)
            << args.front() << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << args.front() << "\n" << run.err;
    }
}

// Without the image module a render fails in one line that names the missing file (exit 3),
// and nothing is written; what needs no picture still runs.
TEST_F(CliEdges, AMissingImageModuleIsOneLineAndWritesNothing) {
    ASSERT_EQ(setenv("SPHEREFLAKE_IMAGE_MODULE", "/nonexistent/libsphereflake_image_io.so", 1),
              0);
    const CliRun run = run_cli(dir_, plus(kSmallRender, {"-o", "x.png", "--stats", "s.json"}));
    const CliRun info = run_cli(dir_, {"info", "--level", "4"});
    unsetenv("SPHEREFLAKE_IMAGE_MODULE");
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_EQ(line_count(run.err), 1u) << run.err;
    EXPECT_NE(run.err.find("/nonexistent/libsphereflake_image_io.so"), std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
    EXPECT_FALSE(fs::exists(dir_ / "s.json"));
    EXPECT_TRUE(test::temporaries_in(dir_).empty());
    EXPECT_EQ(info.exit_code, 0) << info.err;
}

TEST_F(CliEdges, ACountRefusalNamesOnlyWhatCounts) {
    const CliRun run =
        run_cli(dir_, plus(kSmallRender, {"--backend", "embree-spheres", "--count"}));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("--count"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("--heatmap"), std::string::npos) << run.err;
}

TEST_F(CliEdges, StatsOfAHeatmapKeepTheRunsFields) {
    const CliRun run = run_cli(
        dir_, plus(kSmallRender, {"--heatmap", "nodes", "--stats", "s.json", "--quiet"}));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto stats = nlohmann::json::parse(test::read_text(dir_ / "s.json"));
    for (const char* field :
         {"backend", "isa", "level", "spheres", "width", "height", "spp", "threads",
          "build_seconds", "memory_bytes", "bytes_per_sphere", "nodes", "peak_rss_bytes",
          "output", "heatmap", "unit", "max", "mean", "raw_values"})
        EXPECT_TRUE(stats.contains(field)) << field;
}

TEST_F(CliEdges, CompareColumnsStayAlignedForLongSpecs) {
    const CliRun run =
        run_cli(dir_, plus(kSmallCompare, {"--backend", "bvh8:leaf=8,cost=4,isa=sse2",
                                           "--backend", "embree-user:quality=high,compact"}));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    // The last column (result) starts at one place in the header and every row.
    std::vector<std::size_t> result_column;
    std::size_t start = run.out.find('\n') + 1;  // after the tolerance line
    for (std::size_t end; (end = run.out.find('\n', start)) != std::string::npos;
         start = end + 1)
        result_column.push_back(run.out.substr(start, end - start).rfind(' '));
    ASSERT_EQ(result_column.size(), 4u) << run.out;  // header and three rows
    for (std::size_t column : result_column)
        EXPECT_EQ(column, result_column.front()) << run.out;
}

// --- A file system out of inodes or space: exit 3, like any write failure --------------

/// A small tmpfs mounted at `dir` for the life of the object; `mounted` is false where this
/// process may not mount (not root, or in a container without the right).
struct SmallFileSystem {
    fs::path dir;
    bool mounted = false;
    SmallFileSystem(fs::path where, const std::string& options) : dir(std::move(where)) {
        fs::create_directories(dir);
        mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    }
    ~SmallFileSystem() {
        if (mounted) ::umount(dir.c_str());
    }
};

TEST_F(CliEdges, AFullInodeTableIsExitThreeLikeAFullDisk) {
    SmallFileSystem small(dir_ / "small", "size=1m,nr_inodes=4");
    if (!small.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    // Fill the inode table: the root directory holds one, files take the rest.
    for (int i = 0; i < 16; ++i) std::ofstream(small.dir / ("f" + std::to_string(i)));
    const CliRun run = run_cli(dir_, plus(kSmallRender, {"-o", "small/out.png"}));
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_NE(run.err.find("No space left on device"), std::string::npos) << run.err;
    EXPECT_EQ(line_count(run.err), 1u) << run.err;
}

TEST_F(CliEdges, AFullDiskNamesTheFileOnceAndTheRealReasonInEveryFormat) {
    SmallFileSystem small(dir_ / "small", "size=64k");
    if (!small.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    // Leave less room than any 256x256 picture needs.
    std::ofstream(small.dir / "filler", std::ios::binary) << std::string(60 * 1024, 'x');
    for (const char* name : {"o.png", "o.tif", "o.exr", "o.ppm", "o.pgm"}) {
        const std::string target = std::string("small/") + name;
        const CliRun run =
            run_cli(dir_, {"render", "--level", "3", "--size", "256", "-o", target});
        EXPECT_EQ(run.exit_code, 3) << name << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << name << run.err;
        EXPECT_NE(run.err.find("No space left on device"), std::string::npos)
            << name << run.err;
        EXPECT_EQ(run.err.find(".tmp"), std::string::npos) << name << ": " << run.err;
        const std::size_t first = run.err.find("'" + target + "'");
        EXPECT_NE(first, std::string::npos) << run.err;
        EXPECT_EQ(run.err.find("'" + target + "'", first + 1), std::string::npos)
            << name << ": named once: " << run.err;
        EXPECT_FALSE(fs::exists(small.dir / name));
        EXPECT_EQ(test::temporaries_in(small.dir), std::vector<std::string>{});
    }
}

}  // namespace
}  // namespace sphereflake
