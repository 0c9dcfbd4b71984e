// diff and compare as regression gates: constructed image pairs and paths, one case each of
// what a gate must not get wrong.

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "backends/registry.h"
#include "core/image_compare.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::line_count;

constexpr int kW = 40, kH = 25;

/// Writes `values` (kW x kH x channels, row-major) to `path` in `type`.
void write_file(const fs::path& path, int channels, const std::vector<float>& values,
                OIIO::TypeDesc type = OIIO::TypeDesc::UINT8) {
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(kW, kH, channels, type);
    ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, values.data())) << out->geterror();
    ASSERT_TRUE(out->close());
}

/// 8-bit levels spread over the range, the same in every channel.
std::vector<float> levels(int channels) {
    std::vector<float> v(std::size_t(kW) * kH * channels);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float((i / channels * 7) % 256) / 255.0f;
    return v;
}

float& at(std::vector<float>& v, int channels, int x, int y, int c) {
    return v[(std::size_t(y) * kW + x) * channels + c];
}

/// The format and channels of an image file, as OpenImageIO reads them.
struct FileKind {
    std::string format;
    OIIO::TypeDesc type;
    int channels;
};
FileKind kind_of(const fs::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return {"", OIIO::TypeDesc::UNKNOWN, 0};
    return {in->format_name(), in->spec().format, in->spec().nchannels};
}

class DiffGate : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        base_ = levels(3);
        write_file(dir_ / "rgb.png", 3, base_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    CliRun diff(std::vector<std::string> args) {
        args.insert(args.begin(), "diff");
        // A diff that reads a FIFO would never end: SIGALRM turns that into a failure.
        return test::run_cli_in_child(dir_, args, [] { ::alarm(30); });
    }
    fs::path dir_;
    std::vector<float> base_;
};

TEST_F(DiffGate, AChangeInOneChannelOnlyFailsAndIsLocated) {
    std::vector<float> green = base_;
    at(green, 3, 14, 9, 1) = std::min(1.0f, at(green, 3, 14, 9, 1) + 64 / 255.0f);
    write_file(dir_ / "green.png", 3, green);
    const CliRun run = diff({"rgb.png", "green.png"});
    EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
    EXPECT_NE(run.out.find("1 of 1000 pixels differ"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("at (14, 9) channel G"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("max 0.2510"), std::string::npos) << run.out;
    for (const char* word : {"mean", "RMS", "PSNR", "FAIL"})
        EXPECT_NE(run.out.find(word), std::string::npos) << word << " in " << run.out;
}

// A grey file is compared with a colour one as R = G = B (a grey render written as PPM,
// which holds colour only, equals its PNG); other channel counts fail, naming both.
TEST_F(DiffGate, GreyAgainstColourIsComparedAsThreeEqualChannels) {
    std::vector<float> grey(std::size_t(kW) * kH);
    for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = base_[3 * i];  // base_ is R = G = B
    write_file(dir_ / "grey.png", 1, grey);
    const CliRun same = diff({"grey.png", "rgb.png"});
    EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
    EXPECT_NE(same.out.find("0 of 1000 pixels differ"), std::string::npos) << same.out;
    std::vector<float> green = base_;
    at(green, 3, 14, 9, 1) = std::min(1.0f, at(green, 3, 14, 9, 1) + 64 / 255.0f);
    write_file(dir_ / "green.png", 3, green);
    const CliRun colour = diff({"grey.png", "green.png"});
    EXPECT_EQ(colour.exit_code, 1) << colour.out;
    EXPECT_NE(colour.out.find("at (14, 9) channel G"), std::string::npos) << colour.out;
}

// One render written in every output format: every pair of files compares equal (8-bit
// files in their steps, the float EXR brought to them as the program writes them), for the
// grey 2005 scene and the colour balls scene.
TEST_F(DiffGate, OneRenderInEveryFormatPairComparesEqual) {
    struct Case {
        const char* scene;
        std::vector<std::string> formats;
    };
    for (const Case& c : {Case{"2005", {"png", "tif", "ppm", "pgm", "exr"}},
                          Case{"balls", {"png", "tif", "ppm", "exr"}}}) {
        for (const std::string& format : c.formats) {
            const CliRun render =
                test::run_cli(dir_, {"render", "--scene", c.scene, "--level", "3", "--size",
                                     "48x32", "-o", std::string(c.scene) + "." + format});
            ASSERT_EQ(render.exit_code, 0) << render.err;
        }
        for (std::size_t i = 0; i < c.formats.size(); ++i)
            for (std::size_t j = i + 1; j < c.formats.size(); ++j) {
                const std::string a = std::string(c.scene) + "." + c.formats[i],
                                  b = std::string(c.scene) + "." + c.formats[j];
                const CliRun run = diff({a, b});
                EXPECT_EQ(run.exit_code, 0) << a << " vs " << b << ": " << run.out << run.err;
                EXPECT_NE(run.out.find("0 of 1536 pixels differ"), std::string::npos)
                    << run.out;
            }
    }
}

TEST_F(DiffGate, DifferentChannelCountsFailNamingBoth) {
    std::vector<float> grey_alpha(std::size_t(kW) * kH * 2, 1.0f);
    write_file(dir_ / "ga.png", 2, grey_alpha);
    const CliRun run = diff({"ga.png", "rgb.png"});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.out.find("2 channels against 3 channels"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("FAIL"), std::string::npos) << run.out;
}

TEST_F(DiffGate, WarnTierBelowFailAndHardLimitAboveIt) {
    std::vector<float> near = base_;
    for (int x = 0; x < 10; ++x) at(near, 3, x, 3, 0) += 3 / 255.0f;       // 10 pixels, 3 steps
    at(near, 3, 20, 20, 2) = at(near, 3, 20, 20, 2) > 0.5f ? 0.0f : 1.0f;  // one far off
    write_file(dir_ / "near.png", 3, near);

    // Within --fail for all but one pixel (0.1% allowed), over --warn for 11: WARNING, exit 0.
    const CliRun warn = diff(
        {"rgb.png", "near.png", "--fail", "0.1", "--fail-percent", "0.1", "--warn", "0.001"});
    EXPECT_EQ(warn.exit_code, 0) << warn.out << warn.err;
    EXPECT_NE(warn.out.find("WARNING"), std::string::npos) << warn.out;
    const CliRun pass = diff({"rgb.png", "near.png", "--fail", "0.1", "--fail-percent", "0.1",
                              "--warn", "0.001", "--warn-percent", "2"});
    EXPECT_EQ(pass.exit_code, 0);
    EXPECT_NE(pass.out.find(": PASS"), std::string::npos) << pass.out;
    // The single pixel far off fails a hard limit whatever the share allowed.
    const CliRun hard = diff({"rgb.png", "near.png", "--fail", "0.1", "--fail-percent", "100",
                              "--hard-fail", "0.5"});
    EXPECT_EQ(hard.exit_code, 1) << hard.out;
    EXPECT_NE(hard.out.find("hard-fail"), std::string::npos) << hard.out;
    EXPECT_EQ(diff({"rgb.png", "near.png", "--fail", "0.1", "--fail-percent", "100",
                    "--hard-fail", "1"})
                  .exit_code,
              0);
}

TEST_F(DiffGate, TheDifferencePictureTakesTheFormatOfItsExtension) {
    std::vector<float> other = base_;
    at(other, 3, 1, 1, 0) = 1.0f - at(other, 3, 1, 1, 0);
    write_file(dir_ / "other.png", 3, other);
    const struct {
        const char* name;
        const char* format;
        OIIO::TypeDesc type;
        int channels;
    } expected[] = {
        {"d.exr", "openexr", OIIO::TypeDesc::FLOAT, 3},
        {"d.png", "png", OIIO::TypeDesc::UINT8, 3},
        {"d.tif", "tiff", OIIO::TypeDesc::UINT8, 3},
        {"d.tiff", "tiff", OIIO::TypeDesc::UINT8, 3},
        {"d.ppm", "pnm", OIIO::TypeDesc::UINT8, 3},
        {"d.pgm", "pnm", OIIO::TypeDesc::UINT8, 1},
    };
    for (const auto& e : expected) {
        EXPECT_EQ(diff({"rgb.png", "other.png", "-o", e.name}).exit_code, 1) << e.name;
        const FileKind kind = kind_of(dir_ / e.name);
        EXPECT_EQ(kind.format, e.format) << e.name;
        EXPECT_EQ(kind.type, e.type) << e.name;
        EXPECT_EQ(kind.channels, e.channels) << e.name;
    }
    // --od: only when the images differ.
    EXPECT_EQ(diff({"rgb.png", "rgb.png", "-o", "same.png", "--od"}).exit_code, 0);
    EXPECT_FALSE(fs::exists(dir_ / "same.png"));
    EXPECT_EQ(diff({"rgb.png", "other.png", "-o", "od.png", "--od"}).exit_code, 1);
    EXPECT_TRUE(fs::exists(dir_ / "od.png"));
    EXPECT_EQ(diff({"rgb.png", "rgb.png", "-o", "always.png"}).exit_code, 0);
    EXPECT_TRUE(fs::exists(dir_ / "always.png"));
    EXPECT_EQ(diff({"rgb.png", "other.png", "-o", "d.bmp2"}).exit_code, 2);
}

TEST_F(DiffGate, EmptyAndNonRegularPathsAreRefusedBeforeReading) {
    ASSERT_EQ(::mkfifo((dir_ / "fifo.png").c_str(), 0644), 0);
    fs::create_directory(dir_ / "folder.png");
    for (const std::string& bad : {std::string(""), std::string("fifo.png"),
                                   std::string("folder.png"), std::string("/dev/zero")}) {
        for (const bool first : {true, false}) {
            const CliRun run = first ? diff({bad, "rgb.png"}) : diff({"rgb.png", bad});
            EXPECT_EQ(run.exit_code, 2) << "'" << bad << "' " << run.err;
            EXPECT_EQ(line_count(run.err), 1u) << run.err;
            EXPECT_EQ(run.out, "") << "a gate with a bad path must not print a result";
            if (!bad.empty()) {
                EXPECT_NE(run.err.find(bad), std::string::npos) << run.err;
            } else {
                EXPECT_NE(run.err.find("empty"), std::string::npos) << run.err;
            }
        }
    }
}

TEST_F(DiffGate, NanInfiniteAndNegativeTolerancesAreBadInput) {
    for (const char* flag :
         {"--fail", "--fail-percent", "--warn", "--warn-percent", "--hard-fail"})
        for (const char* value : {"nan", "-nan", "inf", "-1"}) {
            const CliRun run = diff({"rgb.png", "rgb.png", flag, value});
            EXPECT_EQ(run.exit_code, 2) << flag << " " << value << ": " << run.out;
            EXPECT_EQ(line_count(run.err), 1u) << run.err;
            EXPECT_NE(run.err.find(flag), std::string::npos) << run.err;
        }
}

TEST_F(DiffGate, AnEightBitPictureEqualsItsExactSixteenBitCopy) {
    write_file(dir_ / "rgb16.png", 3, base_, OIIO::TypeDesc::UINT16);
    write_file(dir_ / "rgb16.tif", 3, base_, OIIO::TypeDesc::UINT16);
    write_file(dir_ / "rgbf.exr", 3, base_, OIIO::TypeDesc::FLOAT);
    ASSERT_EQ(kind_of(dir_ / "rgb16.png").type, OIIO::TypeDesc::UINT16);
    for (const char* copy : {"rgb16.png", "rgb16.tif", "rgbf.exr"}) {
        const CliRun run = diff({"rgb.png", copy});
        EXPECT_EQ(run.exit_code, 0) << copy << ": " << run.out;
        EXPECT_NE(run.out.find("0 of 1000 pixels differ"), std::string::npos) << run.out;
    }
    // One 16-bit step is below the 8-bit grid and is not a difference; one 8-bit step is.
    std::vector<float> step = base_;
    at(step, 3, 5, 5, 0) += 1 / 255.0f;
    write_file(dir_ / "step16.png", 3, step, OIIO::TypeDesc::UINT16);
    EXPECT_EQ(diff({"rgb.png", "step16.png"}).exit_code, 1);
}

TEST_F(DiffGate, LibraryNoiseBecomesOneLineOfOurOwn) {
    const std::string png = test::read_text(dir_ / "rgb.png");
    std::ofstream(dir_ / "cut.png", std::ios::binary) << png.substr(0, png.size() / 2);
    std::ofstream(dir_ / "short.pgm", std::ios::binary) << "P5\n40 25\n255\nabc";
    // A valid PNG header that claims 100000 x 100000 pixels, then the start of its data.
    std::string huge = png.substr(0, 33);
    const auto put32 = [&](std::size_t i, std::uint32_t n) {
        for (int b = 0; b < 4; ++b) huge[i + b] = char(n >> (24 - 8 * b));
    };
    put32(16, 100000);  // width and height, big-endian, in the IHDR chunk
    put32(20, 100000);
    std::uint32_t crc = 0xFFFFFFFFu;  // over the chunk's type and data, as PNG asks
    for (std::size_t i = 12; i < 29; ++i) {
        crc ^= std::uint8_t(huge[i]);
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    put32(29, ~crc);
    std::ofstream(dir_ / "huge.png", std::ios::binary) << huge << png.substr(33);
    for (const char* bad : {"cut.png", "short.pgm", "huge.png"}) {
        const CliRun run = diff({"rgb.png", bad});
        EXPECT_EQ(run.exit_code, 3) << bad << run.out;
        EXPECT_EQ(line_count(run.err), 1u) << bad << ":\n" << run.err;
        EXPECT_EQ(run.err.rfind("sphereflake: cannot read '", 0), 0u) << run.err;
        EXPECT_NE(run.err.find(bad), std::string::npos) << run.err;
        EXPECT_EQ(run.err.find(": \n"), std::string::npos) << "no reason given: " << run.err;
        EXPECT_EQ(run.err.find("DEBUG"), std::string::npos) << run.err;
    }
}

// --- NaN and infinity never pass -----------------------------------------------------

/// kW x kH grey floats at 0.5, with `value` in the box [5, 15) x [5, 10).
std::vector<float> grey_with_box(float value) {
    std::vector<float> v(std::size_t(kW) * kH, 0.5f);
    for (int y = 5; y < 10; ++y)
        for (int x = 5; x < 15; ++x) v[std::size_t(y) * kW + x] = value;
    return v;
}

TEST_F(DiffGate, NanOrInfinitePixelsFailWhateverTheTolerance) {
    // Names without "nan" or "inf" in them: the report must not print such a number.
    write_file(dir_ / "clean.exr", 1, grey_with_box(0.5f), OIIO::TypeDesc::FLOAT);
    write_file(dir_ / "box-n.exr", 1, grey_with_box(NAN), OIIO::TypeDesc::FLOAT);
    write_file(dir_ / "box-i.exr", 1, grey_with_box(INFINITY), OIIO::TypeDesc::FLOAT);
    write_file(dir_ / "all-n.exr", 1, std::vector<float>(std::size_t(kW) * kH, NAN),
               OIIO::TypeDesc::FLOAT);
    const std::vector<std::string> lenient = {"--fail", "1", "--fail-percent", "100",
                                              "--warn", "1", "--warn-percent", "100"};
    for (const auto& [a, b] :
         {std::pair{"box-n.exr", "clean.exr"}, std::pair{"clean.exr", "box-n.exr"},
          std::pair{"box-i.exr", "clean.exr"}, std::pair{"box-n.exr", "box-n.exr"},
          std::pair{"all-n.exr", "all-n.exr"}}) {
        for (bool loose : {false, true}) {
            std::vector<std::string> args = {a, b};
            if (loose) args.insert(args.end(), lenient.begin(), lenient.end());
            const CliRun run = diff(args);
            const std::string what = std::string(a) + " vs " + b + (loose ? " (lenient)" : "");
            EXPECT_EQ(run.exit_code, 1) << what << "\n" << run.out << run.err;
            EXPECT_NE(run.out.find("NaN or infinite"), std::string::npos) << what << run.out;
            // No such number printed ("NaN or infinite" is the report's own words).
            EXPECT_FALSE(
                std::regex_search(run.out, std::regex("(^|[^a-z])(nan|inf)([^a-z]|$)")))
                << what << ": " << run.out;
            EXPECT_EQ(run.out.find("PSNR"), std::string::npos) << what << ": " << run.out;
            const bool all = std::string(a) == "all-n.exr";
            EXPECT_NE(run.out.find(all ? "1000 of them" : "50 of them"), std::string::npos)
                << what << ": " << run.out;
        }
    }
}

TEST(CompareImages, ANanMeanIsANonFinitePixelNotAnEightBitValue) {
    Image a(8, 8), b(8, 8);
    b.mean[9] = NAN;
    b.mean[10] = INFINITY;
    const ImageDifference d = compare_images(a, b, Tolerance{1, 100, 1, 100});
    EXPECT_EQ(d.non_finite, 2u);
    EXPECT_EQ(d.non_finite_x, 1);
    EXPECT_EQ(d.non_finite_y, 1);
    EXPECT_EQ(d.verdict(Tolerance{1, 100, 1, 100}), Verdict::kFail);
    EXPECT_TRUE(std::isnan(d.psnr));
    EXPECT_EQ(d.mean_error, 0.0);
    EXPECT_EQ(compare_images(a, a, {}).non_finite, 0u);
}

// --- Truncated or corrupt inputs are exit 3, whatever the format ----------------------

TEST_F(DiffGate, ATruncatedFileOfEveryFormatReadIsExitThree) {
    // Noise, so that no format compresses the picture into its first bytes.
    std::vector<float> noise(std::size_t(kW) * kH * 3);
    std::uint32_t state = 7;
    for (float& v : noise) {
        state = state * 1664525u + 1013904223u;
        v = float(state >> 24) / 255.0f;
    }
    for (const char* name : {"n.png", "n.pgm", "n.ppm", "n.tif", "n.exr", "n.jpg"}) {
        const int channels = std::string(name) == "n.pgm" ? 1 : 3;
        std::vector<float> values(noise.begin(),
                                  noise.begin() + std::size_t(kW) * kH * channels);
        write_file(dir_ / name, channels, values,
                   std::string(name) == "n.exr" ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
        ASSERT_EQ(diff({name, name}).exit_code, 0) << name;
        const std::string bytes = test::read_text(dir_ / name);
        for (const double keep : {0.1, 0.5, 0.9, 0.99}) {
            const std::string cut = std::string("cut-") + name;
            std::ofstream(dir_ / cut, std::ios::binary)
                << bytes.substr(0, std::size_t(double(bytes.size()) * keep));
            for (const auto& args :
                 {std::vector<std::string>{cut, name}, std::vector<std::string>{name, cut}}) {
                const CliRun run = diff(args);
                const std::string what =
                    std::string(name) + " cut to " + std::to_string(keep) + ": " + run.out;
                EXPECT_EQ(run.exit_code, 3) << what << run.err;
                EXPECT_EQ(line_count(run.err), 1u) << what << run.err;
                EXPECT_NE(run.err.find("cannot read '" + cut + "'"), std::string::npos)
                    << what << run.err;
            }
        }
    }
}

TEST_F(DiffGate, AnImageInAFormatNotReadIsBadInput) {
    write_file(dir_ / "rgb.bmp", 3, base_);
    const CliRun run = diff({"rgb.bmp", "rgb.png"});
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find("rgb.bmp"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("PNG"), std::string::npos) << run.err;  // names what it reads
}

TEST_F(DiffGate, ADifferencePictureThatCannotBeMadeIsSaidToBeMissing) {
    std::vector<float> grey_alpha(std::size_t(kW) * kH * 2, 0.5f);
    write_file(dir_ / "ga.png", 2, grey_alpha);
    const CliRun run = diff({"ga.png", "rgb.png", "-o", "d.png"});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.out.find("-o not written"), std::string::npos) << run.out;
    EXPECT_FALSE(fs::exists(dir_ / "d.png"));
}

// --- compare ----------------------------------------------------------------------------

class CompareGate : public testing::Test {
  protected:
    void SetUp() override { dir_ = test::make_temp_dir(); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(CompareGate, FirstLineStatesTheToleranceAndEveryRowItsVerdict) {
    const CliRun run =
        test::run_cli(dir_, {"compare", "--level", "3", "--size", "32", "--backends",
                             "skiparray,embree-user", "--fail", "0.01"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string first = run.out.substr(0, run.out.find('\n'));
    EXPECT_NE(first.find("tolerance"), std::string::npos) << first;
    EXPECT_NE(first.find("0.01"), std::string::npos) << first;
    EXPECT_NE(run.out.find("result"), std::string::npos) << run.out;
    std::size_t rows = 0;
    for (std::size_t at = run.out.find("PASS"); at != std::string::npos;
         at = run.out.find("PASS", at + 1))
        ++rows;
    EXPECT_EQ(rows, 2u) << run.out;
}

TEST_F(CompareGate, BackendsWithOptionsAreGivenOneByOne) {
    const CliRun run =
        test::run_cli(dir_, {"compare", "--level", "2", "--size", "16", "--backends",
                             "skiparray", "--backend", "embree-user:quality=high,compact",
                             "--backend", "embree-user:path=4", "--quiet"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::exists(dir_ / "compare" / "embree-user_quality_high_compact.png"));
    EXPECT_TRUE(fs::exists(dir_ / "compare" / "embree-user_path_4.png"));
    const CliRun comma = test::run_cli(
        dir_, {"compare", "--backends", "skiparray,embree-user:quality=high,compact"});
    EXPECT_EQ(comma.exit_code, 2);
    EXPECT_NE(comma.err.find("--backend KEY:OPTIONS"), std::string::npos) << comma.err;
}

TEST_F(CompareGate, OnATerminalProgressNamesTheBackendAndHowFarItGot) {
    if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "no script(1) to give a terminal";
    // script(1) runs the command on a pseudo-terminal and copies what it prints.
    const std::string command = "cd '" + dir_.string() + "' && /usr/bin/script -qfc \"'" +
                                SPHEREFLAKE_CLI +
                                "' compare --level 4 --size 64 --backends "
                                "skiparray,embree-user --quiet\" /dev/null > tty.txt 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const std::string seen = test::read_text(dir_ / "tty.txt");
    for (const char* part : {"[1/2] skiparray: building level 4", "[1/2] skiparray: rendering",
                             "[2/2] embree-user: building level 4", "100.0%"})
        EXPECT_NE(seen.find(part), std::string::npos) << part << " in " << seen;
    const std::string render = "cd '" + dir_.string() + "' && /usr/bin/script -qfc \"'" +
                               SPHEREFLAKE_CLI +
                               "' render --level 4 --size 64 --backend embree-spheres "
                               "--quiet\" /dev/null > tty.txt 2>&1";
    ASSERT_EQ(std::system(render.c_str()), 0);
    const std::string rendered = test::read_text(dir_ / "tty.txt");
    for (const char* part : {"embree-spheres: building level 4", "embree-spheres: rendering"})
        EXPECT_NE(rendered.find(part), std::string::npos) << part << " in " << rendered;
}

TEST_F(CompareGate, RegistryToleranceLetsTheDocumentedExamplePassForTheRightReason) {
    const BackendInfo* old = find_backend("skiparray-2005");
    if (!old->tolerance_vs_default) GTEST_SKIP() << "no registry tolerance for skiparray-2005";
    // docs/comparing.md's example at a smaller size: skiparray-2005 differs by design.
    const CliRun run =
        test::run_cli(dir_, {"compare", "--level", "6", "--size", "256", "--backends",
                             "skiparray,skiparray-2005,embree-user,embree-spheres"});
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_NE(run.out.substr(0, run.out.find('\n')).find("registry"), std::string::npos)
        << run.out;
    // The same run held to zero difference fails, and says which backend.
    const CliRun strict =
        test::run_cli(dir_, {"compare", "--level", "6", "--size", "256", "--backends",
                             "skiparray,skiparray-2005", "--fail", "0"});
    EXPECT_EQ(strict.exit_code, 1);
    const std::size_t row = strict.out.find("\nskiparray-2005");
    ASSERT_NE(row, std::string::npos) << strict.out;
    EXPECT_NE(strict.out.substr(row, strict.out.find('\n', row + 1) - row).find("FAIL"),
              std::string::npos)
        << strict.out;
}

}  // namespace
}  // namespace sphereflake
