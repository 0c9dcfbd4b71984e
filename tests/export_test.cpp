// sphereflake export: the scene as NFF, with SPD's balls lines and numbers (SPD-BALLS.md),
// written complete or not at all.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/flake.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

class ExportTest : public testing::Test {
  protected:
    void SetUp() override { dir_ = test::make_temp_dir(); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

std::vector<std::string> lines_of(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<double> numbers_of(const std::string& line) {
    std::istringstream in(line.substr(line.find(' ') + 1));
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
}

// The lines SPD's balls writes before its spheres, in its order (SPD-BALLS.md).
TEST_F(ExportTest, BallsHeaderIsSpdsLinesInSpdsOrder) {
    const auto run = test::run_cli(
        dir_, {"export", "--scene", "balls", "--level", "2", "-o", "balls.nff", "--quiet"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::vector<std::string> want = {"b 0.078 0.361 0.753",
                                           "v",
                                           "from 2.1 1.3 1.7",
                                           "at 0 0 0",
                                           "up 0 0 1",
                                           "angle 45",
                                           "hither 0.01",
                                           "resolution 512 512",
                                           "l 4 3 2",
                                           "l 1 -4 4",
                                           "l -3 1 5",
                                           "f 1 0.75 0.33 0.8 0 100000 0 1",
                                           "p 4",
                                           "12 12 -0.5",
                                           "-12 12 -0.5",
                                           "-12 -12 -0.5",
                                           "12 -12 -0.5",
                                           "f 1 0.9 0.7 0.5 0.5 3.0827 0 1",
                                           "s 0 0 0 0.5"};
    const std::vector<std::string> got = lines_of(dir_ / "balls.nff");
    ASSERT_EQ(got.size(), want.size() + 9);
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]) << "line " << i;
    // The root's first child: 2/3 along SPD's first direction, radius 1/6.
    const std::vector<double> child = numbers_of(got[want.size()]);
    ASSERT_EQ(child.size(), 4u);
    EXPECT_NEAR(child[0], 0.272166, 1e-6);
    EXPECT_NEAR(child[1], 0.272166, 1e-6);
    EXPECT_NEAR(child[2], 0.544331, 1e-6);
    EXPECT_NEAR(child[3], 0.166667, 1e-6);
}

// SF 0-4 is levels 1-5: SPD's sphere counts, in pre-order as the generator numbers them.
TEST_F(ExportTest, BallsSpheresAreTheGeneratorsInPreOrderAtSf0To4) {
    for (int level = 1; level <= 5; ++level) {
        const auto run = test::run_cli(dir_, {"export", "--scene", "balls", "--level",
                                              std::to_string(level), "-o", "b.nff", "--quiet"});
        ASSERT_EQ(run.exit_code, 0) << run.err;
        std::vector<FlakeNode> nodes(flake_sphere_count(level));
        generate_flake(FlakeLayout(level, Placement::kSpd),
                       [&](const FlakeNode& n) { nodes[n.index] = n; });
        std::size_t k = 0, worst_line = 0;
        double worst = 0;
        for (const std::string& line : lines_of(dir_ / "b.nff")) {
            if (line.rfind("s ", 0) != 0) continue;
            ASSERT_LT(k, nodes.size());
            const std::vector<double> v = numbers_of(line);
            const FlakeNode& n = nodes[k];
            const double want[4] = {n.center.x, n.center.y, n.center.z, n.radius};
            for (int i = 0; i < 4; ++i) {
                // %g keeps 6 significant digits: half a unit of the 6th, and noise near 0.
                const double e = std::abs(v[i] - want[i]) / std::max(std::abs(want[i]), 1e-9);
                if (e > worst) worst = e, worst_line = k;
            }
            ++k;
        }
        EXPECT_EQ(k, nodes.size()) << "level " << level;
        EXPECT_LT(worst, 5e-6) << "level " << level << ", sphere " << worst_line;
    }
}

TEST_F(ExportTest, The2005SceneSaysWhatNffCannot) {
    const auto run = test::run_cli(dir_, {"export", "--level", "3", "-o", "f.nff"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("91 spheres"), std::string::npos) << run.out;
    const std::vector<std::string> lines = lines_of(dir_ / "f.nff");
    std::size_t comments = 0, spheres = 0, lights = 0;
    for (const std::string& l : lines) {
        comments += l.rfind("#", 0) == 0;
        spheres += l.rfind("s ", 0) == 0;
        lights += l.rfind("l ", 0) == 0;
    }
    EXPECT_EQ(spheres, 91u);
    EXPECT_EQ(lights, 1u);
    EXPECT_EQ(comments, 2u);  // the camera's half-pixel shift, the directional light
    EXPECT_EQ(lines.at(0), "b 0 0 0");
}

TEST_F(ExportTest, BadInputAndTooBigFilesWriteNothing) {
    const fs::path existing = dir_ / "keep.nff";
    std::ofstream(existing) << "old\n";
    struct Case {
        std::vector<std::string> args;
        int code;
        std::string mention;
    };
    const Case cases[] = {
        {{"export", "-o", "keep.txt"}, 2, ".nff"},
        {{"export", "--scene", "nope", "-o", "keep.nff"}, 2, "--scene"},
        {{"export", "--level", "0", "-o", "keep.nff"}, 2, "--level"},
        {{"export"}, 2, "-o"},
        // Level 20's file would need about 9 EB: refused before a byte is written.
        {{"export", "--level", "20", "-o", "keep.nff"}, 3, "free"},
    };
    for (const Case& c : cases) {
        const auto run = test::run_cli(dir_, c.args);
        EXPECT_EQ(run.exit_code, c.code) << c.args.back() << ": " << run.err;
        EXPECT_NE(run.err.find(c.mention), std::string::npos) << run.err;
        EXPECT_EQ(test::read_text(existing), "old\n");
    }
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) files += entry.is_regular_file();
    EXPECT_EQ(files, 1u);  // no temporary left behind
}

}  // namespace
}  // namespace sphereflake
