// One way to read a number: every integer and real of the command line and of the backend
// specs goes through core/decimal.h. A leading zero is decimal; signs, spaces, hexadecimal,
// exponents in whole numbers, infinities and NaN are refused with the option named.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "backends/registry.h"
#include "core/backend_options.h"
#include "core/decimal.h"
#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

TEST(Decimal, WholeNumbersAreDigitsOnlyAndLeadingZerosAreDecimal) {
    EXPECT_EQ(parse_decimal_whole("016"), 16u);
    EXPECT_EQ(parse_decimal_whole("0"), 0u);
    EXPECT_EQ(parse_decimal_whole("00"), 0u);
    EXPECT_EQ(parse_decimal_whole("18446744073709551615"), UINT64_MAX);
    for (const char* bad : {"", "0x10", "1e1", " 16", "16 ", "+16", "-0", "-1", "1.0", "16a",
                            "18446744073709551616", "\t1", "1\n"})
        EXPECT_FALSE(parse_decimal_whole(bad)) << "'" << bad << "'";
}

TEST(Decimal, RealsArePlainDecimalAndFinite) {
    EXPECT_EQ(parse_decimal_real("016"), 16.0);
    EXPECT_EQ(parse_decimal_real("0.5"), 0.5);
    EXPECT_EQ(parse_decimal_real(".5"), 0.5);
    EXPECT_EQ(parse_decimal_real("1e1"), 10.0);
    EXPECT_EQ(parse_decimal_real("1E-3"), 1e-3);
    EXPECT_EQ(parse_decimal_real("2.5e+2"), 250.0);
    EXPECT_EQ(parse_decimal_real("5."), 5.0);
    for (const char* bad : {"", ".", "e5", "1e", "1e+", "0x10", "0x1p3", " 1", "1 ", "+1", "-0",
                            "-1", "inf", "nan", "NaN", "infinity", "1e400", "1,5", "1..2"})
        EXPECT_FALSE(parse_decimal_real(bad)) << "'" << bad << "'";
}

TEST(BackendOptions, EmptyWordsAndRepeatedNamesAreRefused) {
    const auto split = split_backend_options("bvh8", "leaf=8,isa=avx2,compact", "allowed: x");
    ASSERT_EQ(split.size(), 3u);
    EXPECT_EQ(split[0].name, "leaf");
    EXPECT_EQ(split[0].value, "8");
    EXPECT_TRUE(split[0].has_value);
    EXPECT_EQ(split[2].name, "compact");
    EXPECT_FALSE(split[2].has_value);
    EXPECT_TRUE(split_backend_options("k", "", "").empty());
    for (const char* bad : {",", ",leaf=8", "leaf=8,", "leaf=8,,cost=4", "leaf=8,leaf=4",
                            "isa=avx2,isa=sse2", "compact,compact"})
        EXPECT_THROW(split_backend_options("k", bad, ""), std::invalid_argument) << bad;
}

TEST(BackendOptions, EveryBackendRefusesAStrayCommaAndARepeatedOption) {
    for (const char* spec :
         {"bvh8:,leaf=8", "bvh8:leaf=8,", "bvh8:leaf=8,leaf=4", "flake-wide:isa=sse2,isa=sse2",
          "flake-wide:walk=single,", "flake-procedural:,walk=single", "skiparray:isa=sse2,",
          "skiparray:isa=sse2,isa=sse2", "embree-user:compact,compact", "embree-user:path=8,",
          "embree-spheres:quality=low,quality=high"})
        EXPECT_NE(check_backend_spec(spec), "") << spec;
    EXPECT_EQ(check_backend_spec("bvh8:leaf=016,cost=04"), "");
    for (const char* spec :
         {"bvh8:leaf=0x10", "bvh8:leaf= 8", "bvh8:leaf=+8", "bvh8:leaf=1e1", "bvh8:cost=0x10",
          "bvh8:cost=inf", "bvh8:cost=nan", "bvh8:cost= 4"})
        EXPECT_NE(check_backend_spec(spec), "") << spec;
}

// --- The command line: every numeric option of every command --------------------------

class NumericOptions : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        Image image(8, 8);
        write_image(image, (dir_ / "a.png").string());
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

struct NumericOption {
    std::vector<std::string> command;  ///< everything but the option
    std::string flag;
};

const std::vector<std::string> kRender = {"render", "--level", "2",  "--size",
                                          "8",      "--quiet", "-o", "o.png"};
const std::vector<std::string> kCompare = {"compare",   "--level", "1",          "--size",
                                           "8",         "--quiet", "--backends", "skiparray",
                                           "--out-dir", "cmp"};
const std::vector<std::string> kDiff = {"diff", "a.png", "a.png"};

const NumericOption kOptions[] = {
    {kRender, "--level"},      {kRender, "--size"},
    {kRender, "--spp"},        {kRender, "--threads"},
    {kCompare, "--level"},     {kCompare, "--size"},
    {kCompare, "--spp"},       {kCompare, "--threads"},
    {kCompare, "--fail"},      {kCompare, "--fail-percent"},
    {kCompare, "--warn"},      {kCompare, "--warn-percent"},
    {kCompare, "--hard-fail"}, {kDiff, "--fail"},
    {kDiff, "--fail-percent"}, {kDiff, "--warn"},
    {kDiff, "--warn-percent"}, {kDiff, "--hard-fail"},
    {{"info"}, "--level"},
};

/// `args` with `flag` set to `value`: replaced where the command already gives it (an
/// option given twice is refused, and is not what these tests are about).
std::vector<std::string> with(std::vector<std::string> args, const std::string& flag,
                              const std::string& value) {
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == flag) {
            args[i + 1] = value;
            return args;
        }
    args.push_back(flag);
    args.push_back(value);
    return args;
}

TEST_F(NumericOptions, SignsSpacesHexAndOverflowAreRefusedEverywhere) {
    for (const NumericOption& o : kOptions)
        for (const std::string value :
             {"0x10", " 16", "16 ", "+16", "-0", "18446744073709551616", "1e400", "nan", ""}) {
            // 2^64 is a fine --hard-fail (up to 1e30); 1e400 is its overflow.
            if (o.flag == "--hard-fail" && value == "18446744073709551616") continue;
            const test::CliRun run = test::run_cli(dir_, with(o.command, o.flag, value));
            const std::string what = o.command.front() + " " + o.flag + " '" + value + "'";
            EXPECT_EQ(run.exit_code, 2) << what << "\n" << run.err;
            EXPECT_EQ(test::line_count(run.err), 1u) << what << "\n" << run.err;
            EXPECT_NE(run.err.find(o.flag), std::string::npos) << what << "\n" << run.err;
            EXPECT_NE(run.err.find(o.command.front() + " --help"), std::string::npos)
                << what << ": the hint names the subcommand's help\n"
                << run.err;
        }
}

TEST_F(NumericOptions, WholeNumbersRefuseAnExponentRealsTakeIt) {
    for (const NumericOption& o : kOptions) {
        const bool real = o.flag != "--level" && o.flag != "--size" && o.flag != "--spp" &&
                          o.flag != "--threads";
        const test::CliRun run = test::run_cli(dir_, with(o.command, o.flag, "1e1"));
        // As a real, 1e1 is 10: inside the percent and hard-fail ranges, outside 0..1.
        const bool fits = real && o.flag != "--fail" && o.flag != "--warn";
        EXPECT_EQ(run.exit_code, fits ? 0 : 2) << o.command.front() << " " << o.flag << " 1e1\n"
                                               << run.err;
    }
}

TEST_F(NumericOptions, ALeadingZeroIsSixteenForEveryOption) {
    // 016 is sixteen: taken where sixteen is allowed, refused (naming 16) where it is not.
    for (const NumericOption& o : kOptions) {
        const bool too_large = o.flag == "--fail" || o.flag == "--warn" ||
                               (o.flag == "--level" && o.command.front() != "info");
        const test::CliRun run = test::run_cli(dir_, with(o.command, o.flag, "016"));
        const std::string what = o.command.front() + " " + o.flag + " 016\n" + run.err;
        EXPECT_EQ(run.exit_code, too_large ? 2 : 0) << what;
        if (too_large) {
            EXPECT_NE(run.err.find("16"), std::string::npos) << what;
        }
    }
}

TEST_F(NumericOptions, ALeadingZeroIsDecimalAndTheCheckedValueIsTheUsedOne) {
    // --spp 016 is sixteen samples (CLI11 alone read it as octal 14 and overran a buffer).
    auto run =
        test::run_cli(dir_, {"render", "--level", "02", "--size", "016", "--spp", "016",
                             "--threads", "01", "-o", "o.png", "--stats", "s.json", "--quiet"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto stats = nlohmann::json::parse(test::read_text(dir_ / "s.json"));
    EXPECT_EQ(stats["level"], 2);
    EXPECT_EQ(stats["width"], 16);
    EXPECT_EQ(stats["spp"], 16);
    EXPECT_EQ(stats["threads"], 1);
    // --level 010 is ten, not octal eight.
    run = test::run_cli(dir_, {"info", "--level", "010"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.out.rfind("scene 2005, level 10:", 0), 0u) << run.out;
    // 016 percent is sixteen percent.
    run = test::run_cli(dir_, {"diff", "a.png", "a.png", "--fail-percent", "016"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("(16% allowed)"), std::string::npos) << run.out;
    run = test::run_cli(dir_, with(kCompare, "--spp", "016"));
    EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST_F(NumericOptions, TheLargestAndSmallestValuesAreTaken) {
    const struct {
        std::vector<std::string> args;
        int exit_code;
    } cases[] = {
        {with(kRender, "--size", "1"), 0},
        {with(kRender, "--size", "65536x1"), 0},
        {with(kRender, "--spp", "1"), 0},
        {with(kRender, "--spp", "16"), 0},
        {with(kRender, "--threads", "0"), 0},
        {with(kRender, "--threads", "4096"), 0},
        {with(kRender, "--threads", "4097"), 2},
        {with(kRender, "--level", "1"), 0},
        {{"info", "--level", "20"}, 0},
        {{"info", "--level", "21"}, 2},
        {with(kDiff, "--fail", "0"), 0},
        {with(kDiff, "--fail", "1"), 0},
        {with(kDiff, "--fail", "1.0000001"), 2},
        {with(kDiff, "--fail-percent", "100"), 0},
        {with(kDiff, "--fail-percent", "100.1"), 2},
        {with(kDiff, "--hard-fail", "1e30"), 0},
        {with(kDiff, "--hard-fail", "1e31"), 2},
    };
    for (const auto& c : cases) {
        const test::CliRun run = test::run_cli(dir_, c.args);
        std::string what;
        for (const std::string& a : c.args) what += a + " ";
        EXPECT_EQ(run.exit_code, c.exit_code) << what << "\n" << run.err;
    }
}

}  // namespace
}  // namespace sphereflake
