// compare and diff: the numbers of the table on a constructed pair, the exit codes, files.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/image_compare.h"
#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

/// A 40x25 grey picture and a copy with 10 pixels raised by 3 levels of 255 and one by 40.
std::pair<Image, Image> constructed_pair() {
    Image a(40, 25);
    for (double& m : a.mean) m = 100.5 / 256;  // 8-bit value 100
    Image b = a;
    for (int i = 0; i < 10; ++i) b.mean[i * 37] = 103.5 / 256;
    b.mean[999] = 140.5 / 256;
    return {a, b};
}

TEST(Compare, CountsOfAConstructedDifference) {
    const auto [a, b] = constructed_pair();
    const ImageDifference d = compare_images(a, b, Tolerance{2.0 / 255, 0});
    EXPECT_EQ(d.pixels, 1000u);
    EXPECT_EQ(d.differing, 11u);
    EXPECT_EQ(d.failing, 11u);
    EXPECT_NEAR(d.max_difference, 40.0 / 255, 1e-6);
    EXPECT_NEAR(d.failing_percent(), 1.1, 1e-12);
    EXPECT_FALSE(d.within(Tolerance{2.0 / 255, 1.0}));
    EXPECT_TRUE(d.within(Tolerance{2.0 / 255, 1.1}));
    const ImageDifference only_big = compare_images(a, b, Tolerance{10.0 / 255, 0});
    EXPECT_EQ(only_big.failing, 1u);
    EXPECT_TRUE(std::isinf(compare_images(a, a, {}).psnr));
    EXPECT_GT(d.psnr, 20.0);
}

class CompareCli : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        const auto [a, b] = constructed_pair();
        write_image(a, (dir_ / "golden.png").string());
        write_image(b, (dir_ / "new.png").string());
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(CompareCli, DiffExitCodesFollowTheThresholds) {
    EXPECT_EQ(test::run_cli(dir_, {"diff", "golden.png", "golden.png"}).exit_code, 0);
    const test::CliRun strict = test::run_cli(dir_, {"diff", "golden.png", "new.png"});
    EXPECT_EQ(strict.exit_code, 1);
    EXPECT_NE(strict.out.find("11 of 1000 pixels differ"), std::string::npos) << strict.out;
    // 3 levels pass a threshold of 4/255, the pixel 40 levels off does not; 0.1% allowed.
    EXPECT_EQ(test::run_cli(dir_, {"diff", "golden.png", "new.png", "--fail", "0.0157",
                                   "--fail-percent", "0.1"})
                  .exit_code,
              0);
    EXPECT_EQ(
        test::run_cli(dir_, {"diff", "golden.png", "new.png", "--fail", "0.0157"}).exit_code,
        1);
    EXPECT_EQ(test::run_cli(dir_, {"diff", "golden.png", "new.png", "--fail", "2"}).exit_code,
              2);
    const test::CliRun missing = test::run_cli(dir_, {"diff", "golden.png", "none.png"});
    EXPECT_EQ(missing.exit_code, 3);
    EXPECT_NE(missing.err.find("none.png"), std::string::npos);
    write_image(Image(8, 8), (dir_ / "small.png").string());
    const test::CliRun sizes = test::run_cli(dir_, {"diff", "golden.png", "small.png"});
    EXPECT_EQ(sizes.exit_code, 3);
    EXPECT_NE(sizes.err.find("different sizes"), std::string::npos) << sizes.err;
    EXPECT_EQ(test::run_cli(dir_, {"diff", "golden.png", "new.png", "-o", "d.png"}).exit_code,
              1);
    EXPECT_TRUE(fs::exists(dir_ / "d.png"));
}

// By default compare takes every backend that holds the level: at level 12 only the
// procedural layout, with no other backend's limit in the way; past every limit, a clear
// error.
TEST_F(CompareCli, CompareAtALevelOnlyOneBackendTakes) {
    const test::CliRun deep = test::run_cli(
        dir_, {"compare", "--level", "12", "--size", "16", "--spp", "1", "--json", "t.json"});
    ASSERT_EQ(deep.exit_code, 0) << deep.err;
    const auto table = nlohmann::json::parse(test::read_text(dir_ / "t.json"));
    ASSERT_EQ(table["backends"].size(), 1u);
    EXPECT_EQ(table["reference"], "flake-procedural");
    const test::CliRun past = test::run_cli(dir_, {"compare", "--level", "16", "--size", "16"});
    EXPECT_EQ(past.exit_code, 2);
    EXPECT_NE(past.err.find("no backend takes level 16"), std::string::npos) << past.err;
    EXPECT_NE(past.err.find("deepest any takes is 15"), std::string::npos) << past.err;
    // A backend that cannot take the level is refused with the ones that can.
    const test::CliRun wide = test::run_cli(dir_, {"render", "--level", "12", "-o", "a.png"});
    EXPECT_EQ(wide.exit_code, 2);
    EXPECT_NE(wide.err.find("'flake-wide' takes levels 1 to 11, got 12; level 12 is taken by: "
                            "flake-procedural\n"),
              std::string::npos)
        << wide.err;
    EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

// The table grows row by row: each backend's row reaches a pipe as soon as it is compared,
// while the run's files (renamed into place after the last backend) are not there yet. The
// second backend, bruteforce, takes about half a second here after the first row is out.
TEST_F(CompareCli, CompareStreamsItsTableRowByRow) {
    const std::string command = "cd '" + dir_.string() + "' && " + SPHEREFLAKE_CLI +
                                " compare --level 5 --size 96 --spp 4 --backends "
                                "skiparray,bruteforce --json t.json";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char line[512];
    bool saw_first_row = false;
    while (std::fgets(line, sizeof line, pipe))
        if (std::string(line).rfind("skiparray ", 0) == 0) {
            saw_first_row = true;
            EXPECT_FALSE(fs::exists(dir_ / "t.json")) << "the row came after the files";
            break;
        }
    while (std::fgets(line, sizeof line, pipe)) {
    }
    EXPECT_EQ(pclose(pipe), 0);
    EXPECT_TRUE(saw_first_row);
    EXPECT_TRUE(fs::exists(dir_ / "t.json"));
}

TEST_F(CompareCli, CompareWritesPicturesTableAndJson) {
    const test::CliRun run =
        test::run_cli(dir_, {"compare", "--level", "4", "--size", "64", "--backends",
                             "skiparray,skiparray-2005,embree-user", "--json", "t.json"});
    ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.err;
    for (const char* file : {"skiparray.png", "skiparray-2005.png", "embree-user.png"})
        EXPECT_TRUE(fs::exists(dir_ / "compare" / file)) << file;
    const auto table = nlohmann::json::parse(test::read_text(dir_ / "t.json"));
    ASSERT_EQ(table["backends"].size(), 3u);
    EXPECT_EQ(table["reference"], "skiparray");
    EXPECT_EQ(table["backends"][2]["differing_pixels"], 0);  // embree-user: bit-identical
    EXPECT_FALSE(fs::exists(dir_ / "compare" / "embree-user-diff.png"));
    // Exit 1 exactly when some backend is outside its tolerance (zero, or the registry's).
    bool any_fail = false;
    for (const auto& row : table["backends"]) {
        EXPECT_EQ(row["within"], row["result"] != "FAIL") << row;
        any_fail = any_fail || row["result"] == "FAIL";
    }
    EXPECT_EQ(run.exit_code, any_fail ? 1 : 0);
    const auto old = table["backends"][1];
    if (old["differing_pixels"].get<int>() > 0) {
        EXPECT_TRUE(fs::exists(dir_ / "compare" / "skiparray-2005-diff.png"));
        EXPECT_TRUE(fs::exists(dir_ / "compare" / "skiparray-2005-diff.exr"));
    }
    EXPECT_EQ(test::run_cli(dir_, {"compare", "--level", "4", "--size", "64", "--backends",
                                   "skiparray,embree-user", "--quiet"})
                  .exit_code,
              0);
    EXPECT_EQ(test::run_cli(dir_, {"compare", "--backends", "skiparray,nope"}).exit_code, 2);
    EXPECT_EQ(
        test::run_cli(dir_, {"compare", "--backends", "embree-user:quality=best"}).exit_code,
        2);
}

}  // namespace
}  // namespace sphereflake
